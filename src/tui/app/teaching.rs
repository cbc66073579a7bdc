//! The teaching tools' state: the replay's prompt and actions, the side-by-side view, lessons
//! (following their cues, saving a run as one) and the CSV export.

use crate::learn::Params;

use super::{App, TrainerCmd, live};
use crate::live::pair::{Compare, PairSnapshot};
use crate::live::replaying::ReplayCmd;
use crate::live::trainer::{Event, Then};
use crate::tui::effect::Effect;
use crate::tui::keymap::{Action, KeyMode};
use crate::tui::mode::Mode;

/// An episode being recorded from the replay: the recordings' text so far, a frame a step
/// (only the last frame is kept as a screen: memory grows by what changed, not by screens).
#[derive(Debug, Clone)]
pub struct Recording {
    /// The episode.
    pub episode: u64,
    /// Frames so far.
    pub frames: usize,
    /// The last frame, which the next one's changes are taken against.
    last: Option<ratatui::buffer::Buffer>,
    /// The asciicast so far.
    cast: String,
    /// The animated SVG so far, made where the episode's length is known and short enough
    /// (each frame of it is a whole screen).
    svg: Option<(usize, String)>,
}

/// The longest episode `w` also makes an animated SVG of: every one a recording holds (its
/// frames carry what changed, about 3.5 KB each at 100 × 30).
pub const SVG_MOST_FRAMES: u64 = crate::tui::recording::MAX_FRAMES as u64;

impl App {
    /// `PREFIX-MAZE-seedN.EXT` in the current folder, the maze's name made safe for a file name.
    fn file_name(&self, prefix: &str, seed: u64, ext: &str) -> std::path::PathBuf {
        let name: String =
            self.maze.name.chars().map(|c| if c.is_alphanumeric() || c == '-' { c } else { '_' }).collect();
        std::path::PathBuf::from(format!("{prefix}-{name}-seed{seed}.{ext}"))
    }

    /// `w` in the replay: records the episode from its start, one step a snapshot.
    fn start_recording(&mut self) -> Vec<Effect> {
        let Some(info) = self.snap.as_ref().and_then(|s| s.replay.clone()) else { return vec![] };
        let size = (self.screen.width, self.screen.height);
        let title = format!("{}, episode {}", self.maze.name, info.episode);
        // frames: the episode's start, then one a step
        let svg = info.len.filter(|&n| n <= SVG_MOST_FRAMES).map(|n| (n as usize + 1, String::new()));
        self.recording = Some(Recording {
            episode: info.episode,
            frames: 0,
            last: None,
            cast: crate::tui::recording::cast_header(size, &title),
            svg,
        });
        self.run.paused = true;
        self.message = Some(format!("recording episode {}…", info.episode));
        live([TrainerCmd::SetPaused(true), TrainerCmd::Replay(ReplayCmd::Start)])
    }

    /// A snapshot arrived: while recording, the frame of the step it shows, and the next step;
    /// at the episode's end, the files.
    pub(super) fn record_frame(&mut self) {
        let Some(info) = self.snap.as_ref().and_then(|s| s.replay.clone()) else { return };
        let Some(rec) = self.recording.as_ref() else { return };
        // the episode's start (step 0) first, then each step: frame k shows step k
        if info.episode != rec.episode || info.pos != rec.frames as u64 {
            return; // not the step awaited (an older snapshot): wait for the next
        }
        let area = ratatui::layout::Rect::new(0, 0, self.screen.width, self.screen.height);
        let mut buf = ratatui::buffer::Buffer::empty(area);
        // the frame as the replay shows it, without the recording's own message
        let said = self.message.take();
        self.view.recorded = true;
        ratatui::widgets::Widget::render(&*self, area, &mut buf);
        self.view.recorded = false;
        self.message = said;
        let Some(rec) = self.recording.as_mut() else { return };
        rec.cast.push_str(&crate::tui::recording::cast_frame(rec.frames, 8.0, rec.last.as_ref(), &buf));
        if let Some((n, svg)) = rec.svg.as_mut() {
            svg.push_str(&crate::tui::recording::svg_frame(rec.frames, *n, 8.0, rec.last.as_ref(), &buf));
        }
        rec.frames += 1;
        rec.last = Some(buf);
        let Some(rec) = self.recording.as_ref() else { return };
        if info.ended || rec.frames > crate::tui::recording::MAX_FRAMES {
            let Some(mut rec) = self.recording.take() else { return };
            let stem = self.file_name("qmaze-episode", self.run.seed, "cast");
            let stem = stem.with_file_name(format!(
                "{}-ep{}",
                stem.file_stem().map_or_else(String::new, |s| s.to_string_lossy().into_owned()),
                rec.episode
            ));
            self.message =
                Some(format!("episode {}: {} recorded", rec.episode, crate::live::count(rec.frames as u64, "frame")));
            self.pending.push(Effect::SavePicture { path: stem.with_extension("cast"), text: rec.cast });
            match rec.svg.take() {
                Some((n, mut svg)) if n == rec.frames => {
                    svg.push_str(crate::tui::recording::SVG_END);
                    self.pending.push(Effect::SavePicture { path: stem.with_extension("svg"), text: svg });
                }
                _ => {
                    self.message = Some(format!(
                        "episode {}: {} frames recorded (the .cast only: an animated SVG is made of episodes of up to {SVG_MOST_FRAMES} steps)",
                        rec.episode, rec.frames
                    ));
                }
            }
        } else {
            self.message =
                Some(format!("recording episode {}: {}…", rec.episode, crate::live::count(rec.frames as u64, "frame")));
            self.pending.push(Effect::Live(TrainerCmd::Replay(ReplayCmd::Forward)));
        }
    }

    /// `P`: the screen as it is now, drawn again off screen and written as SVG.
    pub(super) fn save_screen(&self) -> Effect {
        let area = ratatui::layout::Rect::new(0, 0, self.screen.width, self.screen.height);
        let mut buf = ratatui::buffer::Buffer::empty(area);
        ratatui::widgets::Widget::render(self, area, &mut buf);
        let episodes = self.snap.as_ref().map_or(0, |s| s.counts.episodes);
        let path = self.file_name("qmaze-screen", self.run.seed, "svg");
        let path = path.with_file_name(format!(
            "{}-ep{episodes}.svg",
            path.file_stem().map_or_else(String::new, |s| s.to_string_lossy().into_owned())
        ));
        Effect::SavePicture { path, text: crate::tui::svg::screen(&buf) }
    }

    /// Opens the side-by-side view of `params`, paused (the live run waits).
    pub fn open_compare(&mut self, params: [Params; 2]) -> Vec<Effect> {
        self.mode = Mode::Compare(Box::new(Compare { params, snap: None, rival: None }));
        self.run.paused = true;
        vec![Effect::Live(TrainerCmd::SetPaused(true)), Effect::StartPair(params)]
    }

    /// The side-by-side view's latest.
    pub fn receive_pair(&mut self, snap: Box<PairSnapshot>) {
        match &mut self.mode {
            Mode::Compare(c) => c.snap = Some(snap),
            Mode::Confirm(q) => {
                if let Some(c) = q.over.as_mut() {
                    c.snap = Some(snap);
                }
            }
            _ => {}
        }
    }

    /// An action in the side-by-side view: time, speed, resets and the view's switches work on
    /// both sides; `c` goes back to the live run.
    pub(super) fn compare_update(&mut self, action: Action) -> Vec<Effect> {
        match action {
            Action::Compare => self.close_side_by_side(),
            Action::Quit => self.quit_asked(),
            Action::ResetQ | Action::NewSeed => self.ask_first_over(action).unwrap_or_else(|| {
                // nothing trained yet: afresh at once
                if action == Action::NewSeed {
                    self.run.seed = self.run.seed.wrapping_add(1);
                }
                let Mode::Compare(c) = &mut self.mode else { return vec![] };
                c.snap = None;
                vec![Effect::StopPair, Effect::StartPair(c.params)]
            }),
            other => self.run_action(other).into_iter().map(Effect::Pair).collect(),
        }
    }

    /// This run as a lesson: the maze, the seed, the starting parameters, each change of rates
    /// at its episode, and the notes of the lesson being played.
    #[must_use]
    pub fn as_lesson(&self) -> Option<crate::lesson::Lesson> {
        use crate::lesson::{Cue, Lesson, StartingParams};
        let s = self.snap.as_ref()?;
        let mut timeline: Vec<Cue> = s
            .curves
            .changes
            .iter()
            .map(|&(episode, alpha, gamma, epsilon)| Cue {
                episode,
                alpha: Some(alpha),
                gamma: Some(gamma),
                epsilon: Some(epsilon),
                note: None,
                pause: false,
                expect: None,
                expect_right: None,
            })
            .collect();
        if let Some((_, cues)) = &self.run.lesson {
            timeline.extend(cues.iter().filter(|c| c.note.is_some() || c.pause).map(|c| Cue {
                alpha: None,
                gamma: None,
                epsilon: None,
                ..c.clone()
            }));
        }
        timeline.sort_by_key(|c| c.episode);
        let maze = self.files.maze.as_ref().map_or_else(|| self.maze.name.clone(), |p| p.display().to_string());
        let p = &s.curves.start;
        Some(Lesson {
            title: self.run.lesson.as_ref().map_or_else(|| format!("a run on {}", self.maze.name), |l| l.0.clone()),
            maze,
            seed: s.seed,
            compare: None,
            params: StartingParams {
                algorithm: Some(p.algorithm.name().to_owned()),
                alpha: Some(p.alpha),
                gamma: Some(p.gamma),
                epsilon: Some(p.epsilon.start),
                lambda: p.algorithm.traces().then_some(p.lambda),
                rewards: crate::maze::reading::Reading::of(&self.maze.rewards).map(|r| r.name().to_owned()),
                slip: (self.maze.slip > 0.0).then_some(self.maze.slip),
                planning: p.improves().then_some(p.improved.planning),
            },
            operate_in: None,
            timeline,
        })
    }

    /// `L`: this run as a lesson file, written by the runner; its maze named as the lesson
    /// will find it (a built-in's name, or the file's path from the lesson's folder). A maze
    /// file outside that folder is refused with the reason: the lesson could not be played.
    pub(super) fn save_lesson(&mut self) -> Vec<Effect> {
        let Some(mut lesson) = self.as_lesson() else {
            self.message = Some(String::from("nothing to save yet"));
            return vec![];
        };
        let path = self.file_name("lesson", lesson.seed, "toml");
        if let Some(file) = &self.files.maze {
            let Some(reference) = crate::lesson::maze_reference(&path, file) else {
                self.message = Some(format!(
                    "not saved: a lesson names its maze by a built-in's name or a file in the lesson's folder, \
                     and {} is outside this one; start qmaze where the maze is, or copy it here",
                    file.display()
                ));
                return vec![];
            };
            lesson.maze = reference;
        }
        vec![Effect::SaveLesson { path, text: lesson.to_toml() }]
    }

    /// A notice as the screen says it: what may follow named with its key in the keys in force.
    fn notice_message(&self, n: &crate::live::trainer::Notice) -> String {
        let key = |a| self.keymap.of(KeyMode::Live).main_keys(a);
        match n.then {
            None => n.text.clone(),
            Some(Then::GoOn) => format!("{}. {} goes on", n.text, key(Action::TogglePause)),
            Some(Then::StartAgain) => format!("{}; {} starts again", n.text, key(Action::ResetQ)),
            Some(Then::LearnFirst) => format!(
                "{}: {} goes back to learning and {} trains it; {} lets a planner drive",
                n.text,
                key(Action::ToggleStage),
                key(Action::TogglePause),
                key(Action::CycleDriver)
            ),
        }
    }

    /// What happened on the trainer, once each, in order: a notice is said, a pause the run
    /// made by itself is the screen's too, the rates a cue set are the ones in force, and an
    /// export is handed to the runner to write (off the screen's thread).
    pub fn event(&mut self, event: Event) {
        match event {
            Event::Notice(notice, params) => {
                self.message = Some(self.notice_message(&notice));
                // the trainer's run is the one shown: a change it refused is not in force
                self.run.params = params;
            }
            Event::Paused(_) => self.run.paused = true,
            Event::Rates { alpha, gamma, epsilon } => {
                self.run.params.alpha = alpha;
                self.run.params.gamma = gamma;
                self.run.params.epsilon.start = epsilon;
            }
            Event::Export(job) => self.pending.push(Effect::Export(job)),
            // the copies side by side, if that is still the view
            Event::SideBySide(job) if self.rival() == Some(job.rival) => self.pending.push(Effect::RunPair(job)),
            Event::SideBySide(_) => {}
        }
    }

    /// Writes the learning curves shown to the export file; says what it did.
    pub(super) fn export_csv(&mut self) -> Vec<Effect> {
        let path = self.files.export.clone().unwrap_or_else(|| self.file_name("qmaze-curves", self.run.seed, "csv"));
        self.message = Some(format!("writing {}…", path.display()));
        live([TrainerCmd::Export { path, free: self.files.export.is_none() }])
    }

    /// An action while the replay's episode number is asked for.
    pub(super) fn replay_prompt_update(&mut self, action: Action) -> Vec<Effect> {
        let Mode::ReplayPrompt(input) = &mut self.mode else { return vec![] };
        if input.type_action(action, 18, |c| c.is_ascii_digit()) {
            return vec![];
        }
        let text = &input.text;
        match action {
            Action::Cancel => self.mode = Mode::Live,
            Action::Quit => {
                self.mode = Mode::Live;
                return self.quit_asked();
            }
            Action::Submit => {
                let (first, last) = self.snap.as_ref().map_or((1, 0), |s| (s.replay_from, s.counts.episodes));
                match text.parse::<u64>() {
                    Ok(k) if (first..=last).contains(&k) => {
                        self.mode = Mode::Replay;
                        self.run.paused = true;
                        return live([TrainerCmd::SetPaused(true), TrainerCmd::Replay(ReplayCmd::Open(k))]);
                    }
                    _ => self.message = Some(format!("episodes {first} to {last} can be replayed")),
                }
            }
            _ => {}
        }
        vec![]
    }

    /// An action during a replay: step either way, play, or back to live.
    pub(super) fn replay_update(&mut self, action: Action) -> Vec<Effect> {
        let cmd = match action {
            Action::Back => ReplayCmd::Back,
            Action::Forward => ReplayCmd::Forward,
            Action::ToStart => ReplayCmd::Start,
            Action::ToEnd => ReplayCmd::End,
            Action::Close => {
                self.mode = Mode::Live;
                self.run.paused = true;
                return live([TrainerCmd::SetPaused(true), TrainerCmd::Replay(ReplayCmd::Close)]);
            }
            Action::Quit => return self.quit_asked(),
            Action::Click(col, row) => return self.click(col, row),
            Action::RecordEpisode => return self.start_recording(),
            other => return live(self.run_action(other)),
        };
        let mut cmds = if self.run.paused { vec![] } else { vec![TrainerCmd::SetPaused(true)] };
        self.run.paused = true;
        cmds.push(TrainerCmd::Replay(cmd));
        live(cmds)
    }
}
