//! The compile pipeline: load → validate → translate → write.
//!
//! Every way of turning a system into an [`Analysis`] goes through it: `plp
//! compile`, `plp export`, `plp verify`, `plp bench compile` (which times
//! its steps), the build-script helper [`crate::build`], and the tests of
//! all of them; so the benchmark measures the code that ships.
//!
//! The pipeline takes its input by value and frees what a step no longer
//! needs as soon as it is done with it: the loader's and validation's
//! findings (once the [`Observer`] has seen them) on a thread of their own
//! while the system is translated; the PLPs once their automata are built,
//! the rest of the system on the thread pool while the file is written
//! (see [`Input`](plp_core::translate::Input)). A system of 90,000 PLPs is
//! millions of small allocations: freeing them item by item on the way
//! would cost a noticeable share of a compile.
//!
//! ```
//! use plp::pipeline::{Pipeline, Source};
//! let path = std::env::temp_dir().join("plp-pipeline-doc.xml");
//! let system = plp::reference::door_crossing()?;
//! let compiled = Pipeline::new()
//!     .query("Pr[<=30](<> cross_door.done)")
//!     .compile(Source::System(system), &path, &Default::default(), &mut ())?;
//! assert_eq!(compiled.plps, 3);
//! assert!(compiled.file_bytes > 0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::path::{Path, PathBuf};

use plp_core::Diagnostics;
use plp_core::model::System;
use plp_core::translate::TranslateOptions;

use crate::Analysis;

/// Where a system comes from.
#[derive(Debug)]
pub enum Source {
    /// A system in memory: built with the builder or the macros, or a
    /// reference system.
    System(System),
    /// The original tool's inputs, as its `-verify` mode takes them.
    OriginalFormat {
        /// The directory of PLP documents.
        plp_dir: PathBuf,
        /// The control graph document.
        control_graph: PathBuf,
        /// The configurations document.
        configurations: PathBuf,
    },
    /// A system document (`<name>.plp.json`, see [`crate::system_file`]).
    Document(PathBuf),
}

/// A step of the pipeline.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Step {
    /// Reading the inputs (nothing for a system in memory).
    Load,
    /// Checking the model.
    Validate,
    /// Building the network of automata.
    Translate,
    /// Writing the UPPAAL file.
    Write,
}

/// Told about each step of a run as it ends, with the warnings found by
/// then that it has not been told of: after [`Step::Validate`] the
/// loader's and validation's, after [`Step::Translate`] translation's. A
/// command prints them; a benchmark times the steps.
pub trait Observer {
    /// `step` has ended with these `warnings`.
    fn step_done(&mut self, step: Step, warnings: &Diagnostics);
}

/// Observes nothing.
impl Observer for () {
    fn step_done(&mut self, _: Step, _: &Diagnostics) {}
}

/// How to run the pipeline: how to load the original format, how to
/// translate, and the queries the model carries.
#[derive(Debug, Clone, Default)]
#[must_use]
pub struct Pipeline {
    load: plp_xml::LoadOptions,
    translate: TranslateOptions,
    queries: Vec<String>,
}

/// What a run of the pipeline made.
#[derive(Debug)]
pub struct Compiled {
    /// The analysis (the network and its queries).
    pub analysis: Analysis,
    /// How many PLPs the system had.
    pub plps: usize,
    /// How many control nodes the system had.
    pub nodes: usize,
    /// The size of the file written, in bytes (0 when none was written).
    pub file_bytes: u64,
}

impl Pipeline {
    /// A pipeline with default options and no queries.
    pub fn new() -> Pipeline {
        Pipeline::default()
    }

    /// How the original tool's inputs are loaded (for instance how many
    /// warnings of each code are kept).
    pub fn load_options(mut self, options: plp_xml::LoadOptions) -> Pipeline {
        self.load = options;
        self
    }

    /// How the system is translated.
    pub fn translate_options(mut self, options: TranslateOptions) -> Pipeline {
        self.translate = options;
        self
    }

    /// Adds a query to the model (checked and written into the UPPAAL file).
    pub fn query(mut self, query: impl Into<String>) -> Pipeline {
        self.queries.push(query.into());
        self
    }

    /// Adds queries to the model.
    pub fn queries<S: Into<String>>(mut self, queries: impl IntoIterator<Item = S>) -> Pipeline {
        self.queries.extend(queries.into_iter().map(Into::into));
        self
    }

    /// Load → validate → translate: the [`Analysis`], and the system's size.
    ///
    /// # Errors
    /// Every error of loading (with its warnings), of validation, of the
    /// queries, or of translation.
    pub fn analysis(
        &self,
        source: Source,
        observer: &mut dyn Observer,
    ) -> Result<Compiled, Diagnostics> {
        let (system, findings) = self.checked_system(source, observer)?;
        let (plps, nodes) = (
            system.plps.len(),
            system.graphs.iter().map(|g| g.nodes.len()).sum(),
        );
        let queries: Vec<&str> = self.queries.iter().map(String::as_str).collect();
        // The findings are freed while the system is translated (with
        // every warning kept, a generated system has one per PLP).
        let analysis = while_freeing(findings, || {
            Analysis::with_options(system, &queries, self.translate.clone())
        })?;
        observer.step_done(Step::Translate, &analysis.translation().warnings);
        Ok(Compiled {
            analysis,
            plps,
            nodes,
            file_bytes: 0,
        })
    }

    /// Load → validate: the checked system and its warnings, for the
    /// commands that read a system without translating it (learning from
    /// logs, monitoring them).
    ///
    /// # Errors
    /// Every error of loading (with its warnings) or of validation.
    ///
    /// ```
    /// use plp::pipeline::{Pipeline, Source};
    /// let door = plp::reference::door_crossing().unwrap();
    /// let (system, warnings) = Pipeline::new().checked_system(Source::System(door), &mut ()).unwrap();
    /// assert!(system.plp("open_door").is_some() && !warnings.has_errors());
    /// ```
    pub fn checked_system(
        &self,
        source: Source,
        observer: &mut dyn Observer,
    ) -> Result<(System, Diagnostics), Diagnostics> {
        let (system, mut findings) = self.load(source, observer)?;
        findings.append(plp_core::validate::validate(&system));
        if findings.has_errors() {
            return Err(findings);
        }
        observer.step_done(Step::Validate, &findings);
        Ok((system, findings))
    }

    /// Load → validate → translate → write `output` (atomically: a
    /// temporary file renamed).
    ///
    /// # Errors
    /// As [`Pipeline::analysis`], and the errors of writing.
    pub fn compile(
        &self,
        source: Source,
        output: &Path,
        write: &plp_uppaal::WriteOptions,
        observer: &mut dyn Observer,
    ) -> Result<Compiled, Diagnostics> {
        let mut compiled = self.analysis(source, observer)?;
        compiled
            .analysis
            .write_uppaal_file(output, write)
            .map_err(|e| Diagnostics::from(e.to_diagnostic()))?;
        compiled.file_bytes = std::fs::metadata(output).map(|m| m.len()).unwrap_or(0);
        observer.step_done(Step::Write, &Diagnostics::new());
        Ok(compiled)
    }

    /// Reads the system: it and the loader's warnings (reported with
    /// validation's findings).
    fn load(
        &self,
        source: Source,
        observer: &mut dyn Observer,
    ) -> Result<(System, Diagnostics), Diagnostics> {
        let loaded = match source {
            Source::System(system) => (system, Diagnostics::new()),
            Source::OriginalFormat {
                plp_dir,
                control_graph,
                configurations,
            } => {
                let project =
                    plp_xml::load_project_with(plp_dir, control_graph, configurations, &self.load)?;
                (project.system, project.warnings)
            }
            Source::Document(path) => (crate::system_file::read(path)?, Diagnostics::new()),
        };
        observer.step_done(Step::Load, &Diagnostics::new());
        Ok(loaded)
    }
}

/// Runs `work` while `value` is freed on a thread of its own, and returns
/// what `work` gave once both are done. A panic while freeing (a bug in a
/// destructor) is raised again here.
fn while_freeing<T: Send + 'static, R>(value: T, work: impl FnOnce() -> R) -> R {
    let freeing = std::thread::spawn(move || drop(value));
    let out = work();
    if let Err(panic) = freeing.join() {
        std::panic::resume_unwind(panic);
    }
    out
}
