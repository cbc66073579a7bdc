//! What a user can ask for: one action enum for every mode (each mode's keymap says which of
//! them it has).

use serde::Deserialize;

use crate::learn::Algorithm;

/// A user's intent, in any mode. The names are those of the keys file (`toggle-pause`); the
/// ones that carry a position or a character come from the mouse or typing, not from a key.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Action {
    /// Leave the app (in the editor: leave the editor, asking about unsaved edits).
    Quit,
    /// Pause or resume training (or a replay's play).
    TogglePause,
    /// One update (pauses first).
    Step,
    /// One whole episode (pauses first).
    Episode,
    /// Ten episodes (pauses first).
    TenEpisodes,
    /// Down the speed ladder.
    Slower,
    /// Up the speed ladder.
    Faster,
    /// α − 0.05.
    AlphaDown,
    /// α + 0.05.
    AlphaUp,
    /// γ − 0.05.
    GammaDown,
    /// γ + 0.05.
    GammaUp,
    /// ε − 0.05.
    EpsilonDown,
    /// ε + 0.05.
    EpsilonUp,
    /// Plain Q-learning.
    UseQ,
    /// Improved Q-learning.
    UseImproved,
    /// SARSA.
    UseSarsa,
    /// Expected SARSA.
    UseExpectedSarsa,
    /// Double Q-learning.
    UseDoubleQ,
    /// Q(λ).
    UseQLambda,
    /// SARSA(λ).
    UseSarsaLambda,
    /// The next combination of improved Q-learning's parts.
    CycleParts,
    /// Zero the Q-table.
    ResetQ,
    /// A new seed.
    NewSeed,
    /// Heatmap on or off.
    ToggleHeatmap,
    /// Policy arrows on or off.
    ToggleArrows,
    /// The maze shows `Q*` (value iteration) in place of the learned `Q`, or back.
    ToggleOptimal,
    /// The maze shows the eligibility traces in place of Q, and back.
    ToggleTraces,
    /// Replay: record the episode, a frame a step, as .cast and animated SVG.
    RecordEpisode,
    /// What is on screen now, as an SVG picture.
    SaveScreen,
    /// Drive the robot by hand: the arrow keys choose its moves.
    Drive,
    /// Driving: move up.
    DriveUp,
    /// Driving: move down.
    DriveDown,
    /// Driving: move left.
    DriveLeft,
    /// Driving: move right.
    DriveRight,
    /// Editor: the cursor's cell becomes a hazard, then an exit, then plain.
    CycleKind,
    /// Noisy moves: slip − 0.1.
    SlipDown,
    /// Slip + 0.1.
    SlipUp,
    /// Greedy path on or off.
    TogglePath,
    /// Zoom out to the whole maze (aggregated cells) or back.
    ToggleZoom,
    /// The view follows the robot again (moving the cursor stops it).
    Follow,
    /// Cursor (or selection) up.
    CursorUp,
    /// Cursor down.
    CursorDown,
    /// Cursor left.
    CursorLeft,
    /// Cursor right.
    CursorRight,
    /// Learning stage ↔ operational stage.
    ToggleStage,
    /// Pause once at convergence, or run on.
    ToggleConvergencePause,
    /// The learning curves' window: all episodes, the last ones, since the last change.
    CycleCurveWindow,
    /// Presentation mode: the maze takes the whole screen.
    TogglePresentation,
    /// The lesson's note: its next lines (from the top again after the last).
    ScrollNote,
    /// Each cell's four action values on the maze.
    ToggleFourValues,
    /// The learning curves' x axis: linear or log.
    ToggleLogX,
    /// The maze picker.
    OpenPicker,
    /// The α × γ sweep view of this maze.
    OpenSweep,
    /// The maze editor, on this maze.
    Edit,
    /// Write the learning curves as CSV.
    ExportCsv,
    /// Replay an episode.
    Replay,
    /// The side-by-side view: two learners in lockstep (and back to one).
    Compare,
    /// Save this run as a lesson file.
    SaveLesson,
    /// The help overlay.
    Help,
    /// Close the open view (picker, sweep, replay) and go back to the live screen.
    Close,
    /// Take the selected item (picker: open the maze; sweep: load the cell's α and γ).
    Choose,
    /// Replay: one step back.
    Back,
    /// Replay: one step on.
    Forward,
    /// Replay: to the episode's start.
    ToStart,
    /// Replay: to its end.
    ToEnd,
    /// A line of input: take it.
    Submit,
    /// Cancel the question (or, in the editor, drop the marked corner and the selection).
    Cancel,
    /// A line of input: the last character off.
    DeleteChar,
    /// A question: yes.
    Yes,
    /// A question: no.
    No,
    /// Unsaved edits: leave without them.
    Discard,
    /// Editor: wall ↔ free at the cursor.
    ToggleWall,
    /// Editor: the start at the cursor.
    PlaceStart,
    /// Editor: the target at the cursor.
    PlaceTarget,
    /// Editor: a new moving obstacle at the cursor.
    AddObstacle,
    /// Editor: the cursor's cell as the selected mover's next waypoint.
    AddWaypoint,
    /// Editor: the selected mover's last waypoint off.
    RemoveWaypoint,
    /// Editor: the next obstacle, the target, none.
    SelectNext,
    /// Editor: the selected mover's next motion.
    CycleMotion,
    /// Editor: the selected mover's period − 1.
    PeriodDown,
    /// Editor: the selected mover's period + 1.
    PeriodUp,
    /// Editor: delete the selected obstacle (or stop the target).
    DeleteSelected,
    /// Editor: the selected mover's area, corner then corner.
    SetArea,
    /// Editor: the selected mover may go anywhere.
    ClearArea,
    /// Editor: a rectangle of walls, first corner then the opposite one.
    FillWalls,
    /// Editor: a rectangle of free cells.
    FillFree,
    /// Editor: no walls, no moving parts.
    ClearMaze,
    /// Editor: another size.
    Resize,
    /// Editor: a generated maze.
    Generate,
    /// Editor: undo.
    Undo,
    /// Editor: redo.
    Redo,
    /// Editor: save.
    Save,
    /// Editor: save as another file.
    SaveAs,
    /// Editor: train on this maze.
    Train,
    /// Generate: random obstacles.
    GenerateRandom,
    /// Generate: a perfect maze.
    GeneratePerfect,
    /// Generate: the paper's first maze (close).
    PaperMaze1,
    /// Generate: the paper's second maze (open).
    PaperMaze2,
    /// Generate: the paper's third maze (random).
    PaperMaze3,
    /// Generate: the paper's fourth maze (zigzag-close).
    PaperMaze4,
    /// Generate: the paper's fifth maze (zigzag-open).
    PaperMaze5,
    /// A character typed into a line of input.
    #[serde(skip)]
    Type(char),
    /// A left click at a screen position (column, row).
    #[serde(skip)]
    Click(u16, u16),
    /// A mouse stroke begins at a screen position: painting walls (`true`) or erasing.
    #[serde(skip)]
    StrokeBegin(u16, u16, bool),
    /// The stroke goes on to a screen position.
    #[serde(skip)]
    StrokeTo(u16, u16),
    /// The mouse button is up.
    #[serde(skip)]
    StrokeEnd,
}

impl Action {
    /// The algorithm an action chooses.
    #[must_use]
    pub const fn algorithm(self) -> Option<Algorithm> {
        match self {
            Self::UseQ => Some(Algorithm::Q),
            Self::UseImproved => Some(Algorithm::Improved),
            Self::UseSarsa => Some(Algorithm::Sarsa),
            Self::UseExpectedSarsa => Some(Algorithm::ExpectedSarsa),
            Self::UseDoubleQ => Some(Algorithm::DoubleQ),
            Self::UseQLambda => Some(Algorithm::QLambda),
            Self::UseSarsaLambda => Some(Algorithm::SarsaLambda),
            _ => None,
        }
    }

    /// The paper maze (0 to 4) a generate action picks.
    #[must_use]
    pub const fn paper_maze(self) -> Option<usize> {
        match self {
            Self::PaperMaze1 => Some(0),
            Self::PaperMaze2 => Some(1),
            Self::PaperMaze3 => Some(2),
            Self::PaperMaze4 => Some(3),
            Self::PaperMaze5 => Some(4),
            _ => None,
        }
    }
}
