//! What a user can ask for: one action enum for every mode (each mode's keymap says which of
//! them it has).

use crate::learn::Algorithm;

crate::named_enum! {
    /// A user's intent, in any mode. The names are those of the keys file (`toggle-pause`); the
    /// ones that carry a position or a character come from the mouse or typing, not from a key.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
    pub enum Action ("action") {
        /// Leave the app (in the editor: leave the editor, asking about unsaved edits).
        Quit = "quit",
        /// Pause or resume training (or a replay's play).
        TogglePause = "toggle-pause",
        /// One update (pauses first).
        Step = "step",
        /// One whole episode (pauses first).
        Episode = "episode",
        /// Ten episodes (pauses first).
        TenEpisodes = "ten-episodes",
        /// Down the speed ladder.
        Slower = "slower",
        /// Up the speed ladder.
        Faster = "faster",
        /// α − 0.05.
        AlphaDown = "alpha-down",
        /// α + 0.05.
        AlphaUp = "alpha-up",
        /// γ − 0.05.
        GammaDown = "gamma-down",
        /// γ + 0.05.
        GammaUp = "gamma-up",
        /// ε − 0.05.
        EpsilonDown = "epsilon-down",
        /// ε + 0.05.
        EpsilonUp = "epsilon-up",
        /// Plain Q-learning.
        UseQ = "use-q",
        /// Improved Q-learning.
        UseImproved = "use-improved",
        /// SARSA.
        UseSarsa = "use-sarsa",
        /// Expected SARSA.
        UseExpectedSarsa = "use-expected-sarsa",
        /// Double Q-learning.
        UseDoubleQ = "use-double-q",
        /// Q(λ).
        UseQLambda = "use-q-lambda",
        /// SARSA(λ).
        UseSarsaLambda = "use-sarsa-lambda",
        /// Dyna-Q.
        UseDynaQ = "use-dyna-q",
        /// The student's own agent (`--agent CMD`).
        UseAgent = "use-agent",
        /// The operational stage's next driver: learned, A*, D* Lite, potential.
        CycleDriver = "cycle-driver",
        /// The next combination of improved Q-learning's parts.
        CycleParts = "cycle-parts",
        /// Zero the Q-table.
        ResetQ = "reset-q",
        /// A new seed.
        NewSeed = "new-seed",
        /// Heatmap on or off.
        ToggleHeatmap = "toggle-heatmap",
        /// Policy arrows on or off.
        ToggleArrows = "toggle-arrows",
        /// The maze shows `Q*` (value iteration) in place of the learned `Q`, or back.
        ToggleOptimal = "toggle-optimal",
        /// The maze shows the eligibility traces in place of Q, and back.
        ToggleTraces = "toggle-traces",
        /// Replay: record the episode, a frame a step, as .cast and animated SVG.
        RecordEpisode = "record-episode",
        /// What is on screen now, as an SVG picture.
        SaveScreen = "save-screen",
        /// Drive the robot by hand: the arrow keys choose its moves.
        Drive = "drive",
        /// Driving: move up.
        DriveUp = "drive-up",
        /// Driving: move down.
        DriveDown = "drive-down",
        /// Driving: move left.
        DriveLeft = "drive-left",
        /// Driving: move right.
        DriveRight = "drive-right",
        /// Editor: the cursor's cell becomes a hazard, then an exit, then plain.
        CycleKind = "cycle-kind",
        /// Noisy moves: slip − 0.1.
        SlipDown = "slip-down",
        /// Slip + 0.1.
        SlipUp = "slip-up",
        /// Greedy path on or off.
        TogglePath = "toggle-path",
        /// Zoom out to the whole maze (aggregated cells) or back.
        ToggleZoom = "toggle-zoom",
        /// The view follows the robot again (moving the cursor stops it).
        Follow = "follow",
        /// Cursor (or selection) up.
        CursorUp = "cursor-up",
        /// Cursor down.
        CursorDown = "cursor-down",
        /// Cursor left.
        CursorLeft = "cursor-left",
        /// Cursor right.
        CursorRight = "cursor-right",
        /// Learning stage ↔ operational stage.
        ToggleStage = "toggle-stage",
        /// Pause once at convergence, or run on.
        ToggleConvergencePause = "toggle-convergence-pause",
        /// The learning curves' window: all episodes, the last ones, since the last change.
        CycleCurveWindow = "cycle-curve-window",
        /// Presentation mode: the maze takes the whole screen.
        TogglePresentation = "toggle-presentation",
        /// The lesson's note: its next lines (from the top again after the last).
        ScrollNote = "scroll-note",
        /// Each cell's four action values on the maze.
        ToggleFourValues = "toggle-four-values",
        /// The learning curves' x axis: linear or log.
        ToggleLogX = "toggle-log-x",
        /// The maze picker.
        OpenPicker = "open-picker",
        /// The α × γ sweep view of this maze.
        OpenSweep = "open-sweep",
        /// The maze editor, on this maze.
        Edit = "edit",
        /// Write the learning curves as CSV.
        ExportCsv = "export-csv",
        /// Replay an episode.
        Replay = "replay",
        /// The side-by-side view: two learners in lockstep (and back to one).
        Compare = "compare",
        /// Save this run as a lesson file.
        SaveLesson = "save-lesson",
        /// The help overlay.
        Help = "help",
        /// Close the open view (picker, sweep, replay) and go back to the live screen.
        Close = "close",
        /// Take the selected item (picker: open the maze; sweep: load the cell's α and γ).
        Choose = "choose",
        /// Replay: one step back.
        Back = "back",
        /// Replay: one step on.
        Forward = "forward",
        /// Replay: to the episode's start.
        ToStart = "to-start",
        /// Replay: to its end.
        ToEnd = "to-end",
        /// A line of input: take it.
        Submit = "submit",
        /// Cancel the question (or, in the editor, drop the marked corner and the selection).
        Cancel = "cancel",
        /// A line of input: the last character off.
        DeleteChar = "delete-char",
        /// A question: yes.
        Yes = "yes",
        /// A question: no.
        No = "no",
        /// Unsaved edits: leave without them.
        Discard = "discard",
        /// Editor: wall ↔ free at the cursor.
        ToggleWall = "toggle-wall",
        /// Editor: the start at the cursor.
        PlaceStart = "place-start",
        /// Editor: the target at the cursor.
        PlaceTarget = "place-target",
        /// Editor: a new moving obstacle at the cursor.
        AddObstacle = "add-obstacle",
        /// Editor: the cursor's cell as the selected mover's next waypoint.
        AddWaypoint = "add-waypoint",
        /// Editor: the selected mover's last waypoint off.
        RemoveWaypoint = "remove-waypoint",
        /// Editor: the next obstacle, the target, none.
        SelectNext = "select-next",
        /// Editor: the selected mover's next motion.
        CycleMotion = "cycle-motion",
        /// Editor: the selected mover's period − 1.
        PeriodDown = "period-down",
        /// Editor: the selected mover's period + 1.
        PeriodUp = "period-up",
        /// Editor: delete the selected obstacle (or stop the target).
        DeleteSelected = "delete-selected",
        /// Editor: the selected mover's area, corner then corner.
        SetArea = "set-area",
        /// Editor: the selected mover may go anywhere.
        ClearArea = "clear-area",
        /// Editor: a rectangle of walls, first corner then the opposite one.
        FillWalls = "fill-walls",
        /// Editor: a rectangle of free cells.
        FillFree = "fill-free",
        /// Editor: no walls, no moving parts.
        ClearMaze = "clear-maze",
        /// Editor: another size.
        Resize = "resize",
        /// Editor: a generated maze.
        Generate = "generate",
        /// Editor: undo.
        Undo = "undo",
        /// Editor: redo.
        Redo = "redo",
        /// Editor: save.
        Save = "save",
        /// Editor: save as another file.
        SaveAs = "save-as",
        /// Editor: train on this maze.
        Train = "train",
        /// Generate: random obstacles.
        GenerateRandom = "generate-random",
        /// Generate: a perfect maze.
        GeneratePerfect = "generate-perfect",
        /// Generate: the paper's first maze (close).
        PaperMaze1 = "paper-maze1",
        /// Generate: the paper's second maze (open).
        PaperMaze2 = "paper-maze2",
        /// Generate: the paper's third maze (random).
        PaperMaze3 = "paper-maze3",
        /// Generate: the paper's fourth maze (zigzag-close).
        PaperMaze4 = "paper-maze4",
        /// Generate: the paper's fifth maze (zigzag-open).
        PaperMaze5 = "paper-maze5",
    }
    unnamed {
        /// A character typed into a line of input.
        Type(char),
        /// A left click at a screen position (column, row).
        Click(u16, u16),
        /// A mouse stroke begins at a screen position: painting walls (`true`) or erasing.
        StrokeBegin(u16, u16, bool),
        /// The stroke goes on to a screen position.
        StrokeTo(u16, u16),
        /// The mouse button is up.
        StrokeEnd,
    }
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
            Self::UseDynaQ => Some(Algorithm::DynaQ),
            Self::UseAgent => Some(Algorithm::Agent),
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
