//! Readers for the original PLP tool's XML formats, and a writer of its PLP
//! documents.
//!
//! Users of the original Java research tool (Kovalchuk & Brafman's
//! `plps_verification`) have PLP documents, control graphs and configuration
//! files. This crate reads them, unchanged, into our model
//! ([`plp_core::model::System`]), so that `plp compile <plp-dir>
//! <control_graph.xml> <configurations.xml>` takes exactly the arguments of
//! the original `-verify` mode.
//!
//! ```
//! let plp = r#"<plps:achieve_plp name="open_door" xmlns:plps="PLP-schemas">
//!   <achievement_goal><predicate_condition name="door_open"/></achievement_goal>
//!   <success_probability><probability value="0.9"/></success_probability>
//!   <runtime_given_success><distribution><uniform>
//!     <lower_bound value="1"/><upper_bound value="2"/>
//!   </uniform></distribution></runtime_given_success>
//!   <general_failure_probability><probability value="0.1"/></general_failure_probability>
//!   <runtime_given_failure/>
//! </plps:achieve_plp>"#;
//! let graph = r#"<control_graph><root root_name="n"/>
//!   <node_sequential node_name="n" start_policy="any_predecessor_done">
//!     <run_plp plp_name="open_door"/>
//!   </node_sequential></control_graph>"#;
//! let config = r#"<configurations><variable name="door_open" value="FALSE"/></configurations>"#;
//! let project = plp_xml::load_project_from_strs(
//!     &[(plp, "open_door.xml")],
//!     (graph, "control_graph.xml"),
//!     (config, "configurations.xml"),
//!     "door",
//! )
//! .unwrap();
//! assert_eq!(project.system.plps[0].name, "open_door");
//! let door = project.system.variable("door_open").unwrap();
//! assert_eq!((door.ty.to_string(), door.initial.to_string()), ("bool".into(), "false".into()));
//! ```
//!
//! # What is read, and how
//!
//! Each module documents its part of the mapping:
//! [`xml`] (the element tree with positions), [`expression`] (the
//! `@value` strings), [`condition`] (the condition language), [`assignment`]
//! (conditions read as assignments), [`effect`] (side effects),
//! [`probability`] (probabilities and failure modes), [`distribution`]
//! (runtimes), [`plp`] (the four kinds), [`graph`] (control graphs),
//! [`config`] (configurations, settings), [`project`] (assembly: globals,
//! types, names), [`names`] (mangling, did-you-mean).
//!
//! [`write`](mod@write) goes the other way: it writes PLPs (learned ones, `plp learn
//! --emit xml`) as PLP documents of the original format, which this reader
//! reads back, and reports with a coded diagnostic what the format cannot
//! hold.
//!
//! The main decisions:
//! - Every global of the original becomes a system declaration: PLP
//!   variables (deduplicated by name; conflicting types are an error),
//!   constants, resources, predicates (boolean variables), configuration
//!   variables, and PLP parameters as variables named `_<plp>_<param>`
//!   exactly as the original, so existing queries and graph updates keep
//!   working. The PLP's expressions use these names, so [`Plp::parameters`]
//!   stays empty and invocations need no bindings.
//! - Numbers are exact decimals, never truncated through `f64` or scaled by
//!   the precision multiplier; times are in the user's time units.
//! - Nothing is dropped silently: what the model cannot represent is an error
//!   with a code (frequency resources, `other_dist`, confidence-interval
//!   observations, OR in a goal, …) or, where the original ignored it anyway
//!   and dropping it loses no behaviour the original had, a warning
//!   (`read_frequency`, progress measures with `@pre`, unknown settings).
//! - Element order: content in another order than the schema's is read, with
//!   a warning (the original's loader did not care about order). Unknown
//!   elements are errors with a did-you-mean.
//!
//! # Bugs of the original tool fixed here (each has a test in `tests/fixes.rs`)
//!
//! | original behaviour | here |
//! |---|---|
//! | range formulas used the minimum for both bounds | each bound with its own inclusivity ([`condition`]) |
//! | OR in a goal/update was treated as AND | error [`Code::NotAssignable`] ([`assignment`]) |
//! | `!=`, `<`, `>` in a goal assigned `c±1` | error [`Code::NotAssignable`] |
//! | exponential rate `(λ·M)/M` per clock tick in integer arithmetic | `Exponential { rate: λ }` per time unit ([`distribution`]) |
//! | gamma's second parameter: named a shape, used as the scale | read as the scale θ |
//! | only the first runtime of a conditional list was used | all cases kept |
//! | `general_failure_probability` ignored | [`Achieve::general_failure`](plp_core::model::Achieve::general_failure) |
//! | unconditional failure modes dropped next to conditional success | kept |
//! | only the first success/failure termination condition kept | all kept |
//! | Detect's goal never loaded | [`Detect::condition`](plp_core::model::Detect::condition) |
//! | crash on a missing `version` attribute | optional |
//! | crash on a failure mode with a `description` | the description becomes the doc |
//! | `observation_goal_condition` threw | read: output = result parameter, ground truth = the condition |
//! | observation correctness ignored | [`Observe::correct`](plp_core::model::Observe::correct) |
//! | quantifiers dropped | our `forall`/`exists` |
//! | unknown `start_policy` treated as "any" | error |
//! | files read in directory-listing order | sorted by file name |
//! | configured values outside their range clamped silently | error [`Code::ValueOutOfRange`] |
//! | unknown settings ignored silently | warning |
//! | duplicate edges between two nodes shared one flag | distinct branches |
//! | a root inside a loop never started | the root is explicit in the model |
//!
//! Reading never panics, whatever the input: every problem is a
//! [`Diagnostic`] with the file, line, column, element and a hint.
//!
//! [`Plp::parameters`]: plp_core::model::Plp::parameters

#![forbid(unsafe_code)]

pub mod assignment;
pub mod condition;
pub mod config;
mod context;
pub mod distribution;
pub mod effect;
pub mod expression;
pub mod generate;
pub mod graph;
pub mod names;
pub mod numbers;
pub mod plp;
pub mod probability;
pub mod project;
mod schema;
mod scope;
mod visit;
pub mod write;
pub mod xml;

use std::path::Path;

use plp_core::diagnostic::{Code, Diagnostic, Diagnostics, SourceLocation};
use plp_core::model::Plp;
use rayon::prelude::*;

pub use config::{Configuration, Settings, read_configurations_str};
pub use graph::{GraphFile, read_control_graph_str};
pub use plp::{PlpDecls, PlpFile, read_plp_str};
pub use project::{LoadOptions, Project, assemble, assemble_with};
pub use scope::{Lenient, NameRef, PredicateUse};

/// The PLP documents of a directory, and notes about the files skipped.
#[derive(Debug, Clone, PartialEq)]
pub struct PlpDir {
    /// The PLPs, in sorted file-name order. Read in parallel straight into
    /// this list, which becomes the system's: a PLP is large, and is never
    /// copied.
    pub plps: Vec<Plp>,
    /// What each document declares and uses, in the same order.
    pub decls: Vec<PlpDecls>,
    /// A [`Code::SkippedFile`] warning per `.xml` file whose root is not a
    /// PLP (glue files, …).
    pub notes: Diagnostics,
}

fn io_error(path: &Path, e: &std::io::Error) -> Diagnostic {
    Diagnostic::error(Code::Io, format!("cannot read `{}`: {e}", path.display()))
        .in_file(SourceLocation {
            file: path.display().to_string(),
            line: 1,
            column: 1,
        })
        .with_help("check that the path exists and is readable")
}

fn read_text(path: &Path) -> Result<String, Diagnostics> {
    let bytes = std::fs::read(path).map_err(|e| Diagnostics::from(io_error(path, &e)))?;
    // Valid UTF-8 (the common case) keeps its buffer; otherwise `decode`
    // locates the first bad byte.
    String::from_utf8(bytes).or_else(|e| {
        xml::decode(e.as_bytes(), &path.display().to_string()).map_err(Diagnostics::from)
    })
}

/// Reads the file at `path` into `buf` and passes its text to `then`. For
/// the many small files of a PLP directory: the buffer is reused from file
/// to file (it is zero-filled once, then only overwritten), the file's size
/// is not asked for, and a file smaller than the buffer takes one read: a
/// regular file gives fewer bytes than asked for only at its end (the
/// directory listing keeps only regular files), so a short read needs no
/// second read to find the end. A file that fills the buffer is read on,
/// the buffer doubling, until a read gives nothing.
fn with_text<T>(
    path: &Path,
    buf: &mut Vec<u8>,
    then: impl FnOnce(&str) -> T,
) -> Result<T, Diagnostics> {
    use std::io::Read as _;
    let failed = |e: std::io::Error| Diagnostics::from(io_error(path, &e));
    let mut file = std::fs::File::open(path).map_err(failed)?;
    if buf.is_empty() {
        buf.resize(READ_BUFFER, 0);
    }
    let mut len = 0;
    loop {
        if len == buf.len() {
            buf.resize(2 * len, 0);
        }
        let n = match file.read(buf.get_mut(len..).unwrap_or_default()) {
            Ok(n) => n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(failed(e)),
        };
        len += n;
        if n == 0 || len < buf.len() {
            break;
        }
    }
    let bytes = buf.get(..len).unwrap_or_default();
    match std::str::from_utf8(bytes) {
        Ok(text) => Ok(then(text)),
        Err(_) => {
            let text =
                xml::decode(bytes, &path.display().to_string()).map_err(Diagnostics::from)?;
            Ok(then(&text))
        }
    }
}

/// The size of each thread's buffer for PLP files (most are a few kB).
const READ_BUFFER: usize = 1 << 14;

/// A path as text, as [`Path::display`] writes it (without formatting when
/// it is UTF-8, as it nearly always is).
fn path_text(path: &Path) -> String {
    match path.to_str() {
        Some(s) => s.to_string(),
        None => path.display().to_string(),
    }
}

/// Reads one PLP document.
///
/// ```no_run
/// let plp = plp_xml::read_plp_file("plps/achieve_move_to.xml").unwrap();
/// println!("{} ({})", plp.plp.name, plp.plp.kind());
/// ```
///
/// # Errors
/// The file cannot be read, or see [`read_plp_str`].
pub fn read_plp_file(path: impl AsRef<Path>) -> Result<PlpFile, Diagnostics> {
    let path = path.as_ref();
    read_plp_str(&read_text(path)?, &path.display().to_string())
}

/// Reads every `*.xml` file (extension in any case) directly in `dir` whose
/// root is one of the four PLP kinds, in sorted file-name order. Other roots
/// (glue files, …) are skipped with a note; files without the extension
/// (such as the examples' `achieve_true_xml` templates) are not looked at.
///
/// ```no_run
/// let dir = plp_xml::read_plp_dir("Examples/example_02/plps").unwrap();
/// assert_eq!(dir.plps.len(), 7);
/// ```
///
/// # Errors
/// The directory cannot be listed, or any PLP document has errors (all
/// documents are read and all their errors returned).
pub fn read_plp_dir(dir: impl AsRef<Path>) -> Result<PlpDir, Diagnostics> {
    let dir = dir.as_ref();
    let entries = std::fs::read_dir(dir).map_err(|e| Diagnostics::from(io_error(dir, &e)))?;
    // (file name, path): names compare as bytes, without parsing paths.
    let mut found: Vec<(std::ffi::OsString, std::path::PathBuf)> = Vec::new();
    for e in entries {
        let e = e.map_err(|e| Diagnostics::from(io_error(dir, &e)))?;
        let name = e.file_name();
        let is_xml = Path::new(&name)
            .extension()
            .and_then(|x| x.to_str())
            .is_some_and(|x| x.eq_ignore_ascii_case("xml"));
        if !is_xml {
            continue;
        }
        // The entry's type needs no system call; a link is followed.
        let is_file = match e.file_type() {
            Ok(t) if !t.is_symlink() => t.is_file(),
            _ => e.path().is_file(),
        };
        if is_file {
            let path = e.path();
            found.push((name, path));
        }
    }
    // Names within a directory are distinct, so an unstable sort is exact.
    found.sort_unstable_by(|a, b| a.0.cmp(&b.0));
    let paths: Vec<std::path::PathBuf> = found.into_iter().map(|(_, p)| p).collect();
    // Files are read and parsed in parallel, each text and element tree
    // dropped as soon as it is read (so one text and one tree per thread
    // are in memory at a time, in a buffer and an arena the thread reuses);
    // the results are kept in sorted order.
    // Written straight into place (no per-thread lists to join).
    let (mut plps, mut reads) = (Vec::new(), Vec::new());
    paths
        .par_iter()
        .map_init(
            || (Vec::new(), xml::Arena::new()),
            |(buf, arena), p| {
                arena.reset();
                let arena = &*arena;
                match with_text(p, buf, |text| read_one(text, &path_text(p), arena)) {
                    Ok(read) => read,
                    Err(e) => (None, Read::Errors(e)),
                }
            },
        )
        .unzip_into_vecs(&mut plps, &mut reads);
    PlpDir::from_reads(plps, reads)
}

/// What one document gave besides its PLP.
enum Read {
    File(PlpDecls),
    Note(Diagnostic),
    Errors(Diagnostics),
}

impl PlpDir {
    /// The documents read, in order, or every error among them.
    fn from_reads(plps: Vec<Option<Plp>>, reads: Vec<Read>) -> Result<PlpDir, Diagnostics> {
        let mut notes = Diagnostics::new();
        let mut errors = Diagnostics::new();
        // Both lists are large: `filter_map` collects them in place, in the
        // allocations of `reads` and `plps` (`flatten` would not).
        let decls = reads
            .into_iter()
            .filter_map(|r| match r {
                Read::File(d) => Some(d),
                Read::Note(n) => {
                    notes.push(n);
                    None
                }
                Read::Errors(e) => {
                    errors.extend(e);
                    None
                }
            })
            .collect();
        if !errors.is_empty() {
            return Err(errors);
        }
        #[allow(clippy::filter_map_identity)]
        let plps = plps
            .into_iter()
            .filter_map(std::convert::identity)
            .collect();
        Ok(PlpDir { plps, decls, notes })
    }
}

/// Parses one PLP document; a document whose root is not a PLP gives a note.
fn read_one(text: &str, file: &str, arena: &xml::Arena) -> (Option<Plp>, Read) {
    let root = match xml::parse_document(text, file, arena) {
        Ok(r) => r,
        Err(e) => return (None, Read::Errors(Diagnostics::from(e))),
    };
    if plp::kind_of_root(root.name).is_none() {
        return (None, Read::Note(
            Diagnostic::warning(
                Code::SkippedFile,
                format!("`{file}` is skipped: its root `<{}>` is not a PLP", root.name),
            )
            .in_file(xml::location(file, root.pos))
            .with_help("only achieve, maintain, observe and detect PLP documents are read; glue files are for code generation"),
        ));
    }
    match plp::read_plp_element(&root, file) {
        Ok(f) => (Some(f.plp), Read::File(f.decls)),
        Err(e) => (None, Read::Errors(e)),
    }
}

/// Reads PLP documents from `(text, file name)` pairs, in the given order,
/// skipping documents whose root is not a PLP (with a note), as
/// [`read_plp_dir`] does.
///
/// # Errors
/// Every error of every document.
pub fn read_plp_strs(docs: &[(&str, &str)]) -> Result<PlpDir, Diagnostics> {
    let mut arena = xml::Arena::new();
    let (plps, reads) = docs
        .iter()
        .map(|(text, file)| {
            arena.reset();
            read_one(text, file, &arena)
        })
        .unzip();
    PlpDir::from_reads(plps, reads)
}

/// Reads a control graph.
///
/// # Errors
/// The file cannot be read, or see [`read_control_graph_str`].
pub fn read_control_graph(path: impl AsRef<Path>) -> Result<GraphFile, Diagnostics> {
    let path = path.as_ref();
    read_control_graph_str(&read_text(path)?, &path.display().to_string())
}

/// Reads a configuration.
///
/// # Errors
/// The file cannot be read, or see [`read_configurations_str`].
pub fn read_configurations(path: impl AsRef<Path>) -> Result<Configuration, Diagnostics> {
    let path = path.as_ref();
    read_configurations_str(&read_text(path)?, &path.display().to_string())
}

/// Loads a whole project: the PLP directory, the control graph and the
/// configuration, the arguments of the original `-verify` mode. The system
/// is named after the directory holding the control graph.
///
/// ```no_run
/// let p = plp_xml::load_project("ex/plps", "ex/control_graph.xml", "ex/configurations.xml").unwrap();
/// for w in &p.warnings { eprintln!("{w}"); }
/// ```
///
/// # Errors
/// Every error of every file and of assembly, with the warnings.
pub fn load_project(
    plp_dir: impl AsRef<Path>,
    control_graph: impl AsRef<Path>,
    configurations: impl AsRef<Path>,
) -> Result<Project, Diagnostics> {
    load_project_with(
        plp_dir,
        control_graph,
        configurations,
        &LoadOptions::default(),
    )
}

/// [`load_project`], with options: for instance keeping only the first
/// few warnings of each code, as `plp compile` does unless it is given
/// `--all-warnings`.
///
/// ```no_run
/// let options = plp_xml::LoadOptions { warnings_per_code: Some(3) };
/// let p = plp_xml::load_project_with("ex/plps", "ex/control_graph.xml", "ex/configurations.xml", &options).unwrap();
/// // The first 3 of each code, and a line counting the rest.
/// eprintln!("{}", p.warnings.folded(3));
/// ```
///
/// # Errors
/// As [`load_project`].
pub fn load_project_with(
    plp_dir: impl AsRef<Path>,
    control_graph: impl AsRef<Path>,
    configurations: impl AsRef<Path>,
    options: &LoadOptions,
) -> Result<Project, Diagnostics> {
    let graph_path = control_graph.as_ref();
    let name = graph_path
        .parent()
        .and_then(|p| p.file_name())
        .and_then(|n| n.to_str())
        .unwrap_or("system")
        .to_string();
    // The graph and the configuration are read on one thread while the
    // others start on the PLPs: reading the graph is sequential, and this
    // way it overlaps the parallel part. Its element tree (an element per
    // run of a PLP) is gone early, before the PLPs have accumulated.
    let (config_path, dir_path) = (configurations.as_ref(), plp_dir.as_ref());
    let ((graph, config), dir) = rayon::join(
        || {
            (
                read_control_graph(graph_path),
                read_configurations(config_path),
            )
        },
        || read_plp_dir(dir_path),
    );
    finish(dir, graph, config, &name, options)
}

/// [`load_project`] from texts: `(text, file name)` for each PLP document,
/// the graph and the configuration.
///
/// # Errors
/// As [`load_project`].
pub fn load_project_from_strs(
    plps: &[(&str, &str)],
    control_graph: (&str, &str),
    configurations: (&str, &str),
    name: &str,
) -> Result<Project, Diagnostics> {
    let dir = read_plp_strs(plps);
    let graph = read_control_graph_str(control_graph.0, control_graph.1);
    let config = read_configurations_str(configurations.0, configurations.1);
    finish(dir, graph, config, name, &LoadOptions::default())
}

fn finish(
    dir: Result<PlpDir, Diagnostics>,
    graph: Result<GraphFile, Diagnostics>,
    config: Result<Configuration, Diagnostics>,
    name: &str,
    options: &LoadOptions,
) -> Result<Project, Diagnostics> {
    match (dir, graph, config) {
        (Ok(dir), Ok(graph), Ok(config)) => assemble_with(dir, graph, config, name, options),
        (dir, graph, config) => {
            let mut all = Diagnostics::new();
            for r in [dir.err(), graph.err(), config.err()].into_iter().flatten() {
                all.extend(r);
            }
            Err(all)
        }
    }
}
