//! `qmaze grade --class DIR`: a whole class graded in one command. Every entry of the folder is
//! a student: `NAME.py` (run by `python3`), an executable file, or a folder holding an
//! `agent.toml` with `command = "…"` (run in that folder). Each is graded as `grade --agent`
//! grades one, several at once, each in a process group and a working folder of its own (a
//! temporary one for a file), a crash or a hang being that student's result, never the run's.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use qmaze::agent::{self, AgentSpec, grade::Grade};
use qmaze::maze::Maze;

/// The largest `agent.toml` read.
const MAX_AGENT_TOML: u64 = 64 * 1024;

/// A student: the name, and the command that runs their agent (`None`: why it cannot run).
struct Student {
    name: String,
    command: Result<String, String>,
}

/// One student's row: their grade, or why they could not be graded.
pub struct Row {
    /// The entry's name.
    pub student: String,
    /// The grade, or the error that ended it (a crash, a hang, a broken protocol, no command).
    pub grade: Result<Grade, String>,
}

/// `'…'` for `sh`, a single quote inside written `'\''`.
fn quoted(path: &Path) -> String {
    format!("'{}'", path.display().to_string().replace('\'', r"'\''"))
}

/// The students of `dir`, by name.
fn students(dir: &Path) -> anyhow::Result<Vec<Student>> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(|e| anyhow::anyhow!("cannot read {}: {e}", dir.display()))? {
        let entry = entry?;
        let path = entry.path();
        let name = entry.file_name().to_string_lossy().into_owned();
        if name.starts_with('.') {
            continue;
        }
        let meta = std::fs::metadata(&path)?;
        let command = if meta.is_dir() {
            folder_command(&path)
        } else if path.extension().is_some_and(|e| e == "py") {
            Ok(format!("python3 {}", quoted(&std::fs::canonicalize(&path)?)))
        } else if is_executable(&meta) {
            Ok(quoted(&std::fs::canonicalize(&path)?))
        } else {
            continue; // a file of another kind: not a submission (a README, a CSV of grades)
        };
        out.push(Student { name, command });
    }
    out.sort_by(|a, b| a.name.cmp(&b.name));
    Ok(out)
}

#[cfg(unix)]
fn is_executable(meta: &std::fs::Metadata) -> bool {
    use std::os::unix::fs::PermissionsExt as _;
    meta.is_file() && meta.permissions().mode() & 0o111 != 0
}

#[cfg(not(unix))]
fn is_executable(meta: &std::fs::Metadata) -> bool {
    meta.is_file()
}

/// A folder's command: its `agent.toml`'s `command`, run in the folder.
fn folder_command(dir: &Path) -> Result<String, String> {
    let file = dir.join("agent.toml");
    let text = qmaze::files::read_text(&file, MAX_AGENT_TOML).map_err(|e| format!("{}: {e}", file.display()))?;
    let value: toml::Table = toml::from_str(&text).map_err(|e| format!("{}: {e}", file.display()))?;
    let command = value
        .get("command")
        .and_then(toml::Value::as_str)
        .ok_or_else(|| format!("{}: no command = \"…\"", file.display()))?;
    let dir = std::fs::canonicalize(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    Ok(format!("cd {} && {command}", quoted(&dir)))
}

/// How long a grade waits: for one answer, and for the whole grade (from its start).
#[derive(Debug, Clone, Copy)]
pub struct Limits {
    /// The longest wait for one answer (`--agent-timeout`).
    pub timeout: std::time::Duration,
    /// The longest a whole grade takes, in seconds (`--time-limit`).
    pub time_limit: f64,
    /// The most memory each of the agent's processes may take, in bytes (`--agent-memory`).
    pub memory: u64,
}

impl Limits {
    /// The agent `command` to grade as `check`, its time limit counted from now, its memory
    /// bounded by the shell that runs it (`ulimit -d`: the data of each process).
    #[must_use]
    pub fn spec(self, command: String, check: qmaze::learn::Algorithm) -> AgentSpec {
        let limit = std::time::Duration::from_secs_f64(self.time_limit);
        let deadline = Some((std::time::Instant::now() + limit, limit));
        AgentSpec { command, timeout: self.timeout, check, deadline, memory: Some(self.memory) }
    }
}

/// Grades every student of `dir` as `check`, on `maze`, `jobs` at once; with `progress` after
/// each.
pub fn grade_all(
    dir: &Path,
    check: qmaze::learn::Algorithm,
    maze: &Maze,
    limits: Limits,
    jobs: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> anyhow::Result<Vec<Row>> {
    let students = students(dir)?;
    let rows: Mutex<Vec<Option<Row>>> = Mutex::new((0..students.len()).map(|_| None).collect());
    let (next, done) = (AtomicUsize::new(0), AtomicUsize::new(0));
    // a file's agent works in a temporary folder of its own, removed after
    let work = tempfile::Builder::new().prefix("qmaze-class-").tempdir()?;
    // part (c)'s bar is the same for every student: computed once
    let bar = agent::grade::Reference::of(maze, check);
    std::thread::scope(|s| {
        for _ in 0..jobs.clamp(1, students.len().max(1)) {
            s.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(st) = students.get(i) else { break };
                    let row = grade_one(st, work.path(), i, (check, &bar), maze, limits);
                    if let Ok(mut rows) = rows.lock() {
                        rows[i] = Some(row);
                    }
                    progress(done.fetch_add(1, Ordering::Relaxed) + 1, students.len());
                }
            });
        }
    });
    let rows = rows.into_inner().map_err(|_| anyhow::anyhow!("a grader's thread failed"))?;
    Ok(rows.into_iter().flatten().collect())
}

fn grade_one(
    st: &Student,
    work: &Path,
    i: usize,
    (check, bar): (qmaze::learn::Algorithm, &agent::grade::Reference),
    maze: &Maze,
    limits: Limits,
) -> Row {
    let grade = st.command.clone().and_then(|command| {
        let own = work.join(format!("student-{i}"));
        std::fs::create_dir_all(&own).map_err(|e| e.to_string())?;
        // a file's agent starts in a folder of its own; a folder's in its folder (its `cd`)
        let command = if command.starts_with("cd ") { command } else { format!("cd {} && {command}", quoted(&own)) };
        let spec = limits.spec(command, check);
        agent::grade::grade_against(&spec, maze, bar).map_err(|e| e.to_string())
    });
    Row { student: st.name.clone(), grade }
}

/// A part's score, or `error`.
fn score(row: &Row, k: usize) -> String {
    match &row.grade {
        Ok(g) => g.parts.get(k).map_or_else(String::new, |p| p.score.clone()),
        Err(_) => String::from("error"),
    }
}

/// The first line of a failing part that says what went wrong, and its hint.
fn first_mismatch_and_hint(row: &Row) -> (String, String) {
    match &row.grade {
        Err(e) => (e.clone(), String::new()),
        Ok(g) => {
            let failed = g.parts.iter().find(|p| p.testable && !p.passed);
            let Some(p) = failed else { return (String::new(), String::new()) };
            let hint = p.details.iter().find(|d| d.starts_with("hint:")).cloned().unwrap_or_default();
            let what = p.details.iter().find(|d| !d.starts_with("hint:")).cloned().unwrap_or_default();
            (format!("({}) {what}", p.name), hint.trim_start_matches("hint: ").to_owned())
        }
    }
}

fn passed(row: &Row) -> &'static str {
    match &row.grade {
        Ok(g) if g.passed => "yes",
        Ok(_) => "no",
        Err(_) => "error",
    }
}

/// A CSV field, quoted when it must be.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) { format!("\"{}\"", s.replace('"', "\"\"")) } else { s.to_owned() }
}

/// The rows as CSV: `student, a, b, c, passed, first mismatch, hint`.
#[must_use]
pub fn csv(rows: &[Row]) -> String {
    let mut out = String::from("student,a,b,c,passed,first mismatch,hint\n");
    for r in rows {
        let (what, hint) = first_mismatch_and_hint(r);
        let fields = [r.student.clone(), score(r, 0), score(r, 1), score(r, 2), passed(r).to_owned(), what, hint];
        let _ = writeln!(out, "{}", fields.iter().map(|f| csv_field(f)).collect::<Vec<_>>().join(","));
    }
    out
}

/// The rows as a Markdown table (a hint's `|` escaped).
#[must_use]
pub fn markdown(rows: &[Row]) -> String {
    let mut out =
        String::from("| student | a | b | c | passed | first mismatch | hint |\n|---|---|---|---|---|---|---|\n");
    for r in rows {
        let (what, hint) = first_mismatch_and_hint(r);
        let cell = |s: &str| s.replace('|', "\\|");
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} | {} |",
            cell(&r.student),
            score(r, 0),
            score(r, 1),
            score(r, 2),
            passed(r),
            cell(&what),
            cell(&hint)
        );
    }
    out
}

/// The rows as JSON: each student with their grade or error.
pub fn json(rows: &[Row]) -> anyhow::Result<String> {
    let v: Vec<serde_json::Value> = rows
        .iter()
        .map(|r| match &r.grade {
            Ok(g) => serde_json::json!({ "student": r.student, "grade": g }),
            Err(e) => serde_json::json!({ "student": r.student, "error": e }),
        })
        .collect();
    Ok(serde_json::to_string(&v)?)
}

/// The rows as the terminal shows them: a column each, the students' names aligned.
#[must_use]
pub fn table(rows: &[Row]) -> String {
    let width = rows.iter().map(|r| r.student.chars().count()).max().unwrap_or(7).max(7);
    let mut out = format!("{:<width$}  {:>6} {:>6} {:>6}  passed  first mismatch / hint\n", "student", "a", "b", "c");
    for r in rows {
        let (what, hint) = first_mismatch_and_hint(r);
        let note = [what, hint].into_iter().filter(|s| !s.is_empty()).collect::<Vec<_>>().join(" · ");
        let _ = writeln!(
            out,
            "{:<width$}  {:>6} {:>6} {:>6}  {:<6}  {note}",
            r.student,
            score(r, 0),
            score(r, 1),
            score(r, 2),
            passed(r)
        );
    }
    let graded = rows.iter().filter(|r| r.grade.is_ok()).count();
    let pass = rows.iter().filter(|r| passed(r) == "yes").count();
    let _ = writeln!(
        out,
        "{} students: {pass} pass, {} do not, {} could not be graded",
        rows.len(),
        graded - pass,
        rows.len() - graded
    );
    out
}

/// Where `--out` writes: refused when it is a student's own entry.
pub fn check_out(out: &Path, dir: &Path) -> anyhow::Result<PathBuf> {
    qmaze::files::check_writable(out).map_err(|e| anyhow::anyhow!("cannot write {}: {e}", out.display()))?;
    let inside = std::fs::canonicalize(qmaze::files::folder_of(out)).ok() == std::fs::canonicalize(dir).ok();
    let student = out.extension().is_some_and(|e| e == "py")
        || out.exists() && std::fs::metadata(out).is_ok_and(|m| is_executable(&m));
    anyhow::ensure!(!(inside && student), "--out {} would replace a student's submission", out.display());
    Ok(out.to_path_buf())
}
