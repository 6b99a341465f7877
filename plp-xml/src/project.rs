//! Project assembly: PLP documents + control graph + configuration → one
//! [`System`].
//!
//! Everything the original tool treats as a global becomes a system-level
//! declaration:
//!
//! - PLP `<variables>`: system variables, deduplicated by name across files;
//!   two declarations with different types are an error
//!   ([`Code::ConflictingDeclaration`]); a variable declared without a type
//!   takes the other's.
//! - PLP `<constants>`: system constants; the same name in two files must
//!   have the same value. A constant without a value takes it from the
//!   configuration (`<variable name="req_speed" value="1"/>`); one that gets
//!   no value anywhere is an error when it is used and a warning (and left
//!   out) when it is not.
//! - Predicates: boolean variables (see [`crate::names`]).
//! - Parameters: variables `_<plp>_<param>` (the original's names), typed by a
//!   `var` of the same name in the PLP or by the configuration's `parameter`
//!   entry. `_<plp>_repeat` (achieve and observe) is declared when the
//!   configuration or the graph names it, and becomes the PLP's `repeat`
//!   condition, as the original's repeat flag.
//! - `<required_resources>`: system resources; a configuration `variable`
//!   naming a resource gives its capacity.
//! - Configuration `variable`s: initial values and ranges, applied in file
//!   order. A value (or bound) naming a constant or an already configured
//!   variable copies its value. An unknown name creates a variable, as in the
//!   original (a warning when nothing uses it: it is probably a typo).
//!
//! Types and ranges of variables:
//! - `boolean`, predicates, and anything whose range or value is
//!   `FALSE..TRUE`/`TRUE`/`FALSE` → `bool`. The numbers 0 and 1 are accepted
//!   for booleans in configuration values, assignments and comparisons (the
//!   original stored booleans as 0/1), and rewritten to `false`/`true`.
//! - `real`, or an untyped variable given a fractional value anywhere
//!   (configuration, assignments, comparisons) → `real`, with the resolution
//!   1/`precision_multiplier` (the next finer power of ten when the
//!   multiplier is not one, and finer still when a literal needs it, so
//!   every value the files mention is exact).
//! - an untyped variable that is assigned a value reading a `real` variable
//!   (`energy_level = energy_level - energy_consumed`) → `real`, followed
//!   through chains of such assignments.
//! - otherwise `int` (`integer` and `string`).
//! - `TRUE`/`FALSE` compared with or assigned to a number are read as 1/0,
//!   with a [`Code::TypeMismatch`] warning per PLP (or graph) and variable:
//!   the original never evaluated conditions, and its `example_00` compares
//!   parameters configured as `0.01` with `TRUE`.
//! - The range comes from the configuration's `min_value`/`max_value`, else
//!   the PLP's first `possible_range` (an excluded bound moves one step
//!   inwards), else `-32768..=32767` (UPPAAL's default `int` range).
//! - The initial value comes from the configuration, else `false` / 0 (the
//!   lowest value when 0 is outside the range). The original left such
//!   variables unset and aborted on the first read.
//! - A configured value outside the range is an error
//!   ([`Code::ValueOutOfRange`]); the original clamped it silently.
//!
//! Name checks: every name used in a PLP, the graph or the configuration must
//! be declared ([`Code::UnknownName`] with did-you-mean, at its file, line and
//! column); PLPs named by `run_plp` and concurrent modules must be loaded
//! ([`Code::UnknownPlp`]); a progress measure with unknown names is dropped
//! with a warning (the original ignored progress measures). Distribution
//! parameters written as expressions are evaluated over constants and initial
//! values (a warning when a variable is read: the model's distributions are
//! fixed when the system is built).
//!
//! Order of work: globals are declared and the configuration applied one
//! file and one entry at a time, as the rules above depend on that order.
//! The passes that look at one PLP at a time (its name checks and the
//! literals its variables meet; then its distribution parameters, its 0/1
//! coercions and its repeat flag) and the finishing of each global run in
//! parallel on a large system (a small one stays on the calling thread).
//! Their results are merged in PLP (and global) order, so the diagnostics,
//! their order and the system are the same as from a sequential run.

use indexmap::IndexMap;
use plp_core::Decimal;
use plp_core::diagnostic::{Code, Diagnostic, Diagnostics, ModelPath, OmittedWarnings};
use plp_core::expr::{Assignment, BinOp, Expr};
use plp_core::hash::{FxBuildHasher, HashMap, HashSet};
use plp_core::model::{
    Constant, Distribution, Given, Initially, Plp, PlpBody, PlpKind, Resource, System, Value,
    VarType, Variable,
};
use rayon::prelude::*;

use crate::PlpDir;
use crate::config::{ConfigEntry, Configuration, Settings};
use crate::distribution::{DistField, PendingParam};
use crate::graph::GraphFile;
use crate::names;
use crate::numbers;
use crate::plp::{DeclType, PlpDecls, RangeDecl};
use crate::scope::Lenient;
use crate::visit::{self, Visitor};
use crate::xml::{Pos, location};

/// A loaded project: the system, the original tool's settings, and every
/// warning found on the way.
#[derive(Debug, Clone, PartialEq)]
pub struct Project {
    /// The system.
    pub system: System,
    /// The configuration's settings.
    pub settings: Settings,
    /// Warnings from every file and from assembly (under
    /// [`LoadOptions::warnings_per_code`], the first few of each code, and
    /// the count of the rest: [`Diagnostics::omitted`]).
    pub warnings: Diagnostics,
}

/// How a project is loaded.
///
/// ```
/// use plp_xml::LoadOptions;
/// // Keep every error, but only the first 3 warnings of each code: the
/// // rest are counted (`Diagnostics::omitted`).
/// let options = LoadOptions { warnings_per_code: Some(3) };
/// assert_eq!(LoadOptions::default().warnings_per_code, None);
/// # let _ = options;
/// ```
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct LoadOptions {
    /// Keep only the first this many warnings of each code (in the order
    /// they are reported) and count the rest; `None` keeps all. A system of
    /// 90,000 generated PLPs can carry the same warning 90,000 times: the
    /// ones not kept are mostly not even made, which saves their time and
    /// memory. Errors are always kept.
    pub warnings_per_code: Option<usize>,
}

#[derive(Debug, Clone, PartialEq)]
enum Kind {
    Variable,
    Constant,
    Predicate,
    Parameter,
    Config,
    Repeat(String),
}

#[derive(Debug, Clone)]
struct Global {
    kind: Kind,
    ty: Option<DeclType>,
    range: Option<(RangeDecl, String, Pos)>,
    const_expr: Option<(Expr, String, Pos)>,
    const_value: Option<Value>,
    value: Option<(Value, String, Pos)>,
    min: Option<(Value, String, Pos)>,
    max: Option<(Value, String, Pos)>,
    file: String,
    pos: Pos,
    doc: String,
}

impl Global {
    fn new(kind: Kind, file: &str, pos: Pos) -> Global {
        Global {
            kind,
            ty: None,
            range: None,
            const_expr: None,
            const_value: None,
            value: None,
            min: None,
            max: None,
            file: file.to_string(),
            pos,
            doc: String::new(),
        }
    }

    fn is_constant(&self) -> bool {
        self.kind == Kind::Constant
    }
}

fn diag(
    error: bool,
    code: Code,
    file: &str,
    pos: Pos,
    path: ModelPath,
    message: impl Into<String>,
    help: impl Into<String>,
) -> Diagnostic {
    let d = if error {
        Diagnostic::error(code, message)
    } else {
        Diagnostic::warning(code, message)
    };
    d.at(path).in_file(location(file, pos)).with_help(help)
}

struct Assembler {
    globals: IndexMap<String, Global, FxBuildHasher>,
    diags: Diagnostics,
    multiplier: u32,
    /// Each PLP name: the index of the (last) PLP so named, and whether one
    /// of them can repeat (achieve and observe PLPs).
    plp_index: HashMap<String, (usize, bool)>,
}

/// Builds a system from read files. `name` names the system. The PLPs of
/// `dir` become the system's (`dir.decls[i]` belongs to `dir.plps[i]`), and
/// its notes come first among the warnings.
///
/// # Errors
/// Every error found, with the files' warnings; see the module docs for the
/// rules.
pub fn assemble(
    dir: PlpDir,
    graph: GraphFile,
    config: Configuration,
    name: &str,
) -> Result<Project, Diagnostics> {
    assemble_with(dir, graph, config, name, &LoadOptions::default())
}

/// [`assemble`], with options.
///
/// # Errors
/// As [`assemble`].
pub fn assemble_with(
    dir: PlpDir,
    graph: GraphFile,
    config: Configuration,
    name: &str,
    options: &LoadOptions,
) -> Result<Project, Diagnostics> {
    let PlpDir {
        mut plps,
        decls: mut files,
        notes,
    } = dir;
    let mut a = Assembler::new(notes, config.settings.precision_multiplier, &plps);
    let mut graph = graph;
    a.collect_warnings(&mut files, &config, &graph, options);
    a.check_unique_plp_names(&plps, &files);
    a.reserve_globals(&files, &graph, &config);
    let mut resources = a.declare_plp_globals(&plps, &files);
    for p in &graph.predicates {
        a.declare_predicate(&p.name, &graph.file, p.pos);
    }
    a.evaluate_constants(false);
    let repeating = a.declare_repeat_flags(&config, &graph);
    let config_created = a.apply_configuration(&config, &plps, &files, &mut resources);
    let (variables, constants) = a.check_names_and_declare(
        (&mut plps, &mut files),
        &mut graph,
        &config,
        &config_created,
        options,
    );
    a.finish_plps_and_graph(
        (&mut plps, files),
        &mut graph,
        &variables,
        &constants,
        repeating,
    );
    let system = System {
        name: names::sanitize(name),
        doc: String::new(),
        variables,
        constants,
        resources,
        plps,
        graphs: vec![graph.graph],
    };
    a.keep_first(options);
    if a.diags.has_errors() {
        return Err(a.diags);
    }
    Ok(Project {
        system,
        settings: config.settings,
        warnings: a.diags,
    })
}

/// Folds `f` over the PLPs, each with its index and declarations, in PLP
/// order: one after the other for few PLPs, else in parallel runs (of
/// `init()` each) whose results `merge` joins in order.
fn fold_plps<A: Send>(
    plps: &mut [Plp],
    files: &mut [PlpDecls],
    init: impl Fn() -> A + Sync + Send,
    f: impl Fn(A, (usize, (&mut Plp, &mut PlpDecls))) -> A + Sync + Send,
    merge: impl Fn(A, A) -> A + Sync + Send,
) -> A {
    if plps.len() < PARALLEL_MIN_PLPS {
        plps.iter_mut().zip(files).enumerate().fold(init(), f)
    } else {
        plps.par_iter_mut()
            .zip(files.par_iter_mut())
            .enumerate()
            .with_min_len(PARALLEL_MIN_LEN)
            .fold(&init, &f)
            .reduce(&init, merge)
    }
}

/// What finishing the PLPs and the graph reads. Its fields are freed in
/// this order, at once, before the system is made.
struct Finishing<'v> {
    /// The boolean variables.
    bools: HashSet<&'v str>,
    /// The numeric variables and constants: TRUE/FALSE compared with or
    /// assigned to these read as 1/0.
    numbers: HashSet<&'v str>,
    /// The values distribution parameters written as expressions read.
    values: Values<'v>,
    /// The PLPs whose repeat flag is declared.
    repeating: HashSet<String>,
}

impl<'v> Finishing<'v> {
    /// What finishing reads, from the system's declarations.
    fn new(
        variables: &'v [Variable],
        constants: &'v [Constant],
        files: &[PlpDecls],
        repeating: HashSet<String>,
    ) -> Finishing<'v> {
        let bools: HashSet<&str> = variables
            .iter()
            .filter(|v| v.ty == VarType::Bool)
            .map(|v| v.name.as_str())
            .collect();
        let numbers: HashSet<&str> = variables
            .iter()
            .filter(|v| v.ty != VarType::Bool)
            .map(|v| v.name.as_str())
            .chain(
                constants
                    .iter()
                    .filter(|c| matches!(c.value, Value::Num(_)))
                    .map(|c| c.name.as_str()),
            )
            .collect();
        let values = Values::new(variables, constants, files);
        Finishing {
            bools,
            numbers,
            values,
            repeating,
        }
    }
}

impl Assembler {
    /// An assembler with the directory's `notes` as its first diagnostics,
    /// and the index of the PLPs' names.
    fn new(notes: Diagnostics, multiplier: u32, plps: &[Plp]) -> Assembler {
        let mut a = Assembler {
            globals: IndexMap::default(),
            diags: notes,
            multiplier,
            plp_index: plp_core::hash::map_with_capacity(plps.len()),
        };
        for (i, p) in plps.iter().enumerate() {
            let repeats = matches!(p.kind(), PlpKind::Achieve | PlpKind::Observe);
            a.plp_index
                .entry(p.name.clone())
                .and_modify(|e| *e = (i, e.1 || repeats))
                .or_insert((i, repeats));
        }
        a
    }

    /// Keeps the first warnings of each code, as many as the options say.
    fn keep_first(&mut self, options: &LoadOptions) {
        if let Some(k) = options.warnings_per_code {
            self.diags.keep_per_code(k);
        }
    }

    /// Takes the files' warnings, then the configuration's and the graph's.
    fn collect_warnings(
        &mut self,
        files: &mut [PlpDecls],
        config: &Configuration,
        graph: &GraphFile,
        options: &LoadOptions,
    ) {
        for f in files {
            self.diags.extend(std::mem::take(&mut f.warnings));
        }
        self.diags.extend(config.warnings.iter().cloned());
        self.diags.extend(graph.warnings.iter().cloned());
        self.keep_first(options);
    }

    /// Reports PLPs named like an earlier one.
    fn check_unique_plp_names(&mut self, plps: &[Plp], files: &[PlpDecls]) {
        let mut seen: HashMap<&str, &str> = plp_core::hash::map_with_capacity(plps.len());
        for (plp, f) in plps.iter().zip(files) {
            if let Some(first) = seen.get(plp.name.as_str()) {
                self.diags.push(diag(
                    true,
                    Code::DuplicateName,
                    &f.file,
                    f.pos,
                    ModelPath::plp(plp.name.clone()),
                    format!(
                        "two PLPs are named `{}` (the other is in {first})",
                        plp.name
                    ),
                    "PLP names are unique within a system; rename one of them",
                ));
            } else {
                seen.insert(&plp.name, &f.file);
            }
        }
    }

    /// Room for the globals the files declare, reserved at once: growing
    /// the table by doubling copies every global made so far.
    fn reserve_globals(&mut self, files: &[PlpDecls], graph: &GraphFile, config: &Configuration) {
        self.globals.reserve(
            files
                .iter()
                .map(|f| f.variables.len() + f.constants.len() + f.parameters.len())
                .sum::<usize>()
                + graph.predicates.len()
                + config.variables.len(),
        );
    }

    /// Declares each PLP's globals; the resources they require, each once.
    fn declare_plp_globals(&mut self, plps: &[Plp], files: &[PlpDecls]) -> Vec<Resource> {
        let mut resources: Vec<Resource> = Vec::new();
        let mut resource_names: HashSet<&str> = HashSet::default();
        for (plp, f) in plps.iter().zip(files) {
            self.declare_plp(&plp.name, f);
            for r in &f.resources {
                if resource_names.insert(&r.name) {
                    resources.push(r.clone());
                }
            }
        }
        resources
    }

    /// Declares the repeat flags named by the configuration or the graph;
    /// the PLPs they belong to.
    fn declare_repeat_flags(
        &mut self,
        config: &Configuration,
        graph: &GraphFile,
    ) -> HashSet<String> {
        let mut repeating: HashSet<String> = HashSet::default();
        for e in &config.variables {
            let n = names::normalize_config_name(&e.name);
            self.declare_repeat(&n, &config.file, e.pos, &mut repeating);
        }
        for r in &graph.refs {
            self.declare_repeat(&r.name, &graph.file, r.pos, &mut repeating);
        }
        repeating
    }

    /// Declares `n` as a repeat flag if it names one and is not declared,
    /// entering its PLP in `repeating`.
    fn declare_repeat(&mut self, n: &str, file: &str, pos: Pos, repeating: &mut HashSet<String>) {
        if let Some(plp) = self.repeats(n).map(str::to_string)
            && !self.globals.contains_key(n)
        {
            let mut g = Global::new(Kind::Repeat(plp.clone()), file, pos);
            g.ty = Some(DeclType::Boolean);
            g.doc = format!("while true, `{plp}` starts again after each run");
            self.globals.insert(n.to_string(), g);
            repeating.insert(plp);
        }
    }

    /// Applies the configuration's variables and parameters, then evaluates
    /// the constants; the variables it created, with their positions.
    fn apply_configuration(
        &mut self,
        config: &Configuration,
        plps: &[Plp],
        files: &[PlpDecls],
        resources: &mut [Resource],
    ) -> Vec<(String, Pos)> {
        let mut config_created: Vec<(String, Pos)> = Vec::new();
        for e in &config.variables {
            self.apply_variable(e, &config.file, resources, &mut config_created);
        }
        for e in &config.parameters {
            self.apply_parameter(e, &config.file, plps, files);
        }
        self.evaluate_constants(true);
        config_created
    }

    /// Checks the names PLP by PLP (and the literals each variable meets),
    /// then the graph's; warns of configured variables used nowhere; then
    /// makes the system's variables and constants.
    fn check_names_and_declare(
        &mut self,
        (plps, files): (&mut [Plp], &mut [PlpDecls]),
        graph: &mut GraphFile,
        config: &Configuration,
        config_created: &[(String, Pos)],
        options: &LoadOptions,
    ) -> (Vec<Variable>, Vec<Constant>) {
        let plp_names: PlpNames = PlpNames {
            list: plps.iter().map(|p| p.name.clone()).collect(),
        };
        let NameChecks {
            diags: plp_diags,
            mut used,
            mut evidence,
            omitted: gated,
        } = self.check_all_plp_names(plps, files, &plp_names, options);
        // Room for every diagnostic of the PLPs, reserved at once: growing a
        // list of many warnings by doubling would hold two copies at its peak.
        self.diags
            .0
            .reserve(plp_diags.iter().map(Vec::len).sum::<usize>());
        for d in plp_diags {
            self.diags.extend(d);
        }
        self.diags.count_omitted(&gated);
        self.keep_first(options);
        self.check_graph_names(graph, files, &plp_names, &mut used);
        self.warn_unused_config_variables(config, config_created, plps, &used);
        // Types, initial values, constants.
        visit::walk_graph(&mut graph.graph, &mut evidence);
        self.finish_declarations(&evidence, &used)
    }

    /// Checks each PLP's names (in parallel for many PLPs), making only the
    /// warnings that can be among the first of their code.
    fn check_all_plp_names(
        &self,
        plps: &mut [Plp],
        files: &mut [PlpDecls],
        plp_names: &PlpNames,
        options: &LoadOptions,
    ) -> NameChecks {
        let gate = options
            .warnings_per_code
            .map(|k| WarningGate::new(k, &self.diags));
        let gate = gate.as_ref();
        let check = |mut acc: NameChecks, (i, (plp, f)): (usize, (&mut Plp, &mut PlpDecls))| {
            self.check_plp_names(plp, f, plp_names, (gate, i), &mut acc);
            acc
        };
        fold_plps(plps, files, NameChecks::default, check, NameChecks::merge)
    }

    /// Warns of each variable the configuration created that nothing uses
    /// (probably a typo), suggesting the names it may mean.
    fn warn_unused_config_variables(
        &mut self,
        config: &Configuration,
        config_created: &[(String, Pos)],
        plps: &[Plp],
        used: &HashSet<String>,
    ) {
        for (n, pos) in config_created {
            if !used.contains(n) {
                let flags: Vec<String> = plps
                    .iter()
                    .filter(|p| matches!(p.kind(), PlpKind::Achieve | PlpKind::Observe))
                    .map(|p| format!("_{}_repeat", p.name))
                    .collect();
                let candidates: Vec<&str> = self
                    .globals
                    .keys()
                    .chain(&flags)
                    .map(String::as_str)
                    .filter(|k| k != n)
                    .collect();
                self.diags.push(diag(
                    false,
                    Code::UndeclaredVariable,
                    &config.file,
                    *pos,
                    ModelPath::variable(n.clone()),
                    format!("`{n}` is declared by no PLP and used nowhere; the configuration creates it anyway"),
                    plp_core::suggest::hint(n, candidates, "remove the entry, or check its spelling"),
                ));
            }
        }
    }

    /// Distribution parameters written as expressions, 0/1 for booleans and
    /// the repeat flags, PLP by PLP (the files are freed then), then 0/1 for
    /// booleans in the graph.
    fn finish_plps_and_graph(
        &mut self,
        (plps, files): (&mut [Plp], Vec<PlpDecls>),
        graph: &mut GraphFile,
        variables: &[Variable],
        constants: &[Constant],
        repeating: HashSet<String>,
    ) {
        let finishing = Finishing::new(variables, constants, &files, repeating);
        self.finish_plps(plps, files, &finishing);
        let mut coerce = Coerce::new(&finishing.bools, &finishing.numbers);
        visit::walk_graph(&mut graph.graph, &mut coerce);
        for var in coerce.truths {
            let pos = graph
                .refs
                .iter()
                .find(|r| r.name == var)
                .map_or_else(Pos::default, |r| r.pos);
            self.diags.push(truth_compared_with_number(
                &var,
                &graph.file,
                pos,
                ModelPath::graph(graph.graph.name.clone()),
            ));
        }
    }

    /// Resolves each PLP's pending distribution parameters, reads TRUE/FALSE
    /// met with numbers as 1/0 and sets the repeat conditions (in parallel
    /// for many PLPs); the files are freed once done.
    fn finish_plps(&mut self, plps: &mut [Plp], mut files: Vec<PlpDecls>, fin: &Finishing<'_>) {
        let finish_plp =
            |mut acc: Vec<Diagnostic>, (_, (plp, f)): (usize, (&mut Plp, &mut PlpDecls))| {
                for p in std::mem::take(&mut f.pending) {
                    resolve_pending(plp, &f.file, &p, &fin.values, &mut acc);
                }
                let mut coerce = Coerce::new(&fin.bools, &fin.numbers);
                visit::walk_plp(plp, &mut coerce);
                for var in coerce.truths {
                    acc.push(truth_compared_with_number(
                        &var,
                        &f.file,
                        f.pos,
                        ModelPath::plp(plp.name.clone()),
                    ));
                }
                if fin.repeating.contains(plp.name.as_str()) {
                    plp.repeat = Some(Expr::Var(format!("_{}_repeat", plp.name)));
                }
                acc
            };
        let pending_diags = fold_plps(
            plps,
            &mut files,
            Vec::new,
            finish_plp,
            |mut earlier, mut later| {
                earlier.append(&mut later);
                earlier
            },
        );
        self.diags.extend(pending_diags);
    }
}

impl Assembler {
    fn conflict(&mut self, name: &str, file: &str, pos: Pos, what: String) {
        let first = self
            .globals
            .get(name)
            .map(|g| format!("{}:{}", g.file, g.pos.line))
            .unwrap_or_default();
        self.diags.push(diag(
            true,
            Code::ConflictingDeclaration,
            file,
            pos,
            ModelPath::variable(name.to_string()),
            format!("`{name}` {what} (first declared at {first})"),
            "declarations of the same global name must agree; rename one or make them equal",
        ));
    }

    fn declare_var(
        &mut self,
        name: &str,
        kind: Kind,
        ty: Option<DeclType>,
        range: Option<&RangeDecl>,
        file: &str,
        pos: Pos,
    ) {
        match self.globals.get_mut(name) {
            None => {
                let mut g = Global::new(kind, file, pos);
                g.ty = ty;
                g.range = range.map(|r| (r.clone(), file.to_string(), pos));
                self.globals.insert(name.to_string(), g);
            }
            Some(g) if g.is_constant() => {
                self.conflict(
                    name,
                    file,
                    pos,
                    "is declared as a variable and as a constant".to_string(),
                );
            }
            Some(g) => {
                let bool_like = |t: Option<DeclType>| t.is_none() || t == Some(DeclType::Boolean);
                let clash = match (g.ty, ty) {
                    (Some(a), Some(b)) => a != b && !(is_int(a) && is_int(b)),
                    _ => false,
                } || (kind == Kind::Predicate && !bool_like(g.ty))
                    || (g.kind == Kind::Predicate && !bool_like(ty));
                if clash {
                    let was = g.ty.map_or("a predicate".to_string(), |t| {
                        format!("{t:?}").to_lowercase()
                    });
                    let now = ty.map_or("a predicate".to_string(), |t| {
                        format!("{t:?}").to_lowercase()
                    });
                    self.conflict(
                        name,
                        file,
                        pos,
                        format!("is declared as {now} here and as {was} elsewhere"),
                    );
                    return;
                }
                if g.ty.is_none() {
                    g.ty = ty;
                }
                if kind == Kind::Predicate {
                    g.ty = Some(DeclType::Boolean);
                }
                if g.range.is_none() {
                    g.range = range.map(|r| (r.clone(), file.to_string(), pos));
                }
            }
        }
    }

    fn declare_predicate(&mut self, name: &str, file: &str, pos: Pos) {
        self.declare_var(
            name,
            Kind::Predicate,
            Some(DeclType::Boolean),
            None,
            file,
            pos,
        );
    }

    fn declare_plp(&mut self, plp: &str, f: &PlpDecls) {
        for v in &f.variables {
            self.declare_var(
                &v.name,
                Kind::Variable,
                v.ty,
                v.range.as_ref(),
                &f.file,
                v.pos,
            );
            if let Some(g) = self.globals.get_mut(&v.name)
                && g.range.is_none()
                && !v.values.is_empty()
            {
                g.range = values_range(&v.values).map(|r| (r, f.file.clone(), v.pos));
            }
        }
        for c in &f.constants {
            match self.globals.get_mut(&c.name) {
                None => {
                    let mut g = Global::new(Kind::Constant, &f.file, c.pos);
                    g.ty = c.ty;
                    g.const_expr = c.value.clone().map(|e| (e, f.file.clone(), c.pos));
                    self.globals.insert(c.name.clone(), g);
                }
                Some(g) if g.is_constant() => match (&g.const_expr, &c.value) {
                    (Some((a, _, _)), Some(b)) if a != b => {
                        let (a, b) = (a.to_string(), b.to_string());
                        self.conflict(
                            &c.name,
                            &f.file,
                            c.pos,
                            format!("has the value {b} here and {a} elsewhere"),
                        );
                    }
                    (None, Some(b)) => g.const_expr = Some((b.clone(), f.file.clone(), c.pos)),
                    _ => {}
                },
                Some(_) => {
                    self.conflict(
                        &c.name,
                        &f.file,
                        c.pos,
                        "is declared as a constant and as a variable".to_string(),
                    );
                }
            }
        }
        for p in &f.parameters {
            let (ty, range) = match &p.decl {
                Some(d) => (d.ty, d.range.as_ref()),
                None => (None, None),
            };
            self.declare_var(&p.variable, Kind::Parameter, ty, range, &f.file, p.pos);
            if let Some(g) = self.globals.get_mut(&p.variable) {
                g.doc = format!("parameter `{}` of `{plp}`", p.local);
            }
        }
        for p in &f.predicates {
            self.declare_predicate(&p.name, &f.file, p.pos);
        }
    }

    /// Evaluates constant expressions (a constant may name another); with
    /// `report`, constants that still have no value are left for
    /// `finish_declarations`, and bad expressions are reported.
    fn evaluate_constants(&mut self, report: bool) {
        loop {
            let mut progress = false;
            let names: Vec<String> = self
                .globals
                .iter()
                .filter(|(_, g)| {
                    g.is_constant() && g.const_value.is_none() && g.const_expr.is_some()
                })
                .map(|(n, _)| n.clone())
                .collect();
            for n in names {
                let Some((e, file, pos)) = self.globals.get(&n).and_then(|g| g.const_expr.clone())
                else {
                    continue;
                };
                let v = match &e {
                    Expr::Bool(b) => Ok(Value::Bool(*b)),
                    Expr::Var(other)
                        if self
                            .known_value(other)
                            .is_some_and(|v| matches!(v, Value::Bool(_))) =>
                    {
                        Ok(self.known_value(other).unwrap_or(Value::Bool(false)))
                    }
                    _ => numbers::eval(&e, &|x| self.known_number(x)).map(|(d, _)| Value::Num(d)),
                };
                match v {
                    Ok(v) => {
                        if let Some(g) = self.globals.get_mut(&n) {
                            g.const_value = Some(v);
                        }
                        progress = true;
                    }
                    Err(msg) if report => {
                        self.diags.push(diag(
                            true,
                            Code::MissingValue,
                            &file,
                            pos,
                            ModelPath::constant(n.clone()),
                            format!("the value `{e}` of constant `{n}` cannot be computed: {msg}"),
                            "a constant's value is a literal or arithmetic over other constants",
                        ));
                        if let Some(g) = self.globals.get_mut(&n) {
                            g.const_expr = None;
                        }
                    }
                    Err(_) => {}
                }
            }
            if !progress {
                break;
            }
        }
    }

    /// The value of a constant, or the configured initial value of a variable.
    fn known_value(&self, name: &str) -> Option<Value> {
        let g = self.globals.get(name)?;
        if g.is_constant() {
            g.const_value
        } else {
            g.value.as_ref().map(|v| v.0)
        }
    }

    fn known_number(&self, name: &str) -> Option<Decimal> {
        match self.known_value(name)? {
            Value::Num(d) => Some(d),
            Value::Bool(b) => Some(Decimal::from(i64::from(b))),
        }
    }

    /// A configured literal or copied value.
    fn config_value(&mut self, text: &str, file: &str, pos: Pos, entry: &str) -> Option<Value> {
        let t = text.trim();
        if t.eq_ignore_ascii_case("TRUE") {
            return Some(Value::Bool(true));
        }
        if t.eq_ignore_ascii_case("FALSE") {
            return Some(Value::Bool(false));
        }
        if t.starts_with(|c: char| c.is_ascii_digit() || c == '-' || c == '+' || c == '.') {
            return match t.parse::<Decimal>() {
                Ok(d) => Some(Value::Num(d)),
                Err(e) => {
                    self.diags.push(diag(
                        true,
                        Code::InvalidNumber,
                        file,
                        pos,
                        ModelPath::variable(entry.to_string()),
                        format!("`{t}` is not a number: {e}"),
                        "write TRUE, FALSE, a decimal number, or the name of a constant or configured variable",
                    ));
                    None
                }
            };
        }
        let n = names::normalize_config_name(t);
        match self.known_value(&n) {
            Some(v) => Some(v),
            None => {
                let known: Vec<&str> = self
                    .globals
                    .iter()
                    .filter(|(_, g)| g.const_value.is_some() || g.value.is_some())
                    .map(|(k, _)| k.as_str())
                    .collect();
                let (code, msg) = if self.globals.contains_key(&n) {
                    (
                        Code::MissingValue,
                        format!("`{n}` has no value yet, so `{entry}` cannot copy it"),
                    )
                } else {
                    (
                        Code::UnknownName,
                        format!("`{t}` is neither a literal nor a constant or configured variable"),
                    )
                };
                self.diags.push(diag(
                    true,
                    code,
                    file,
                    pos,
                    ModelPath::variable(entry.to_string()),
                    msg,
                    plp_core::suggest::hint(
                        &n,
                        known,
                        "configure the named variable earlier in the file, or write a literal",
                    ),
                ));
                None
            }
        }
    }

    fn apply_entry(&mut self, target: &str, e: &ConfigEntry, file: &str) {
        let value = e
            .value
            .as_deref()
            .and_then(|t| self.config_value(t, file, e.attr_pos[0], target));
        let min = e
            .min
            .as_deref()
            .and_then(|t| self.config_value(t, file, e.attr_pos[1], target));
        let max = e
            .max
            .as_deref()
            .and_then(|t| self.config_value(t, file, e.attr_pos[2], target));
        let Some(g) = self.globals.get_mut(target) else {
            return;
        };
        if g.is_constant() {
            if let Some(v) = value {
                match (g.const_value, g.const_expr.is_some()) {
                    (Some(old), _) if old != v => {
                        let d = diag(
                            true,
                            Code::ConflictingDeclaration,
                            file,
                            e.attr_pos[0],
                            ModelPath::constant(target.to_string()),
                            format!(
                                "the configuration gives constant `{target}` the value {v}, but it is {old}"
                            ),
                            "a constant has one value; remove the configuration entry or the PLP's value",
                        );
                        self.diags.push(d);
                    }
                    _ => g.const_value = Some(v),
                }
            }
            if min.is_some() || max.is_some() {
                let d = diag(
                    false,
                    Code::UnsupportedFeature,
                    file,
                    e.pos,
                    ModelPath::constant(target.to_string()),
                    format!("a range for constant `{target}` is ignored"),
                    "constants have one value; remove min_value/max_value",
                );
                self.diags.push(d);
            }
            return;
        }
        if let Some(v) = value {
            g.value = Some((v, file.to_string(), e.attr_pos[0]));
        }
        if let Some(v) = min {
            g.min = Some((v, file.to_string(), e.attr_pos[1]));
        }
        if let Some(v) = max {
            g.max = Some((v, file.to_string(), e.attr_pos[2]));
        }
    }

    fn apply_variable(
        &mut self,
        e: &ConfigEntry,
        file: &str,
        resources: &mut [Resource],
        created: &mut Vec<(String, Pos)>,
    ) {
        let n = names::normalize_config_name(&e.name);
        if !names::is_identifier(&n) {
            self.diags.push(diag(
                true,
                Code::InvalidName,
                file,
                e.pos,
                ModelPath::variable(n.clone()),
                format!("`{}` is not a variable name", e.name),
                "use letters, digits and `_`, or a predicate `name(field, …)`",
            ));
            return;
        }
        if !self.globals.contains_key(&n) {
            if let Some(r) = resources.iter_mut().find(|r| r.name == n) {
                match e
                    .value
                    .as_deref()
                    .and_then(|t| self.config_value(t, file, e.attr_pos[0], &n))
                {
                    Some(Value::Num(c)) => r.capacity = Some(c),
                    Some(Value::Bool(_)) => self.diags.push(diag(
                        true,
                        Code::InvalidAttribute,
                        file,
                        e.attr_pos[0],
                        ModelPath::root().push(plp_core::diagnostic::PathItem::Resource(n.clone())),
                        format!("resource `{n}` is given a boolean capacity"),
                        "a resource's value is the amount available, a number",
                    )),
                    None => {}
                }
                return;
            }
            self.globals
                .insert(n.clone(), Global::new(Kind::Config, file, e.pos));
            created.push((n.clone(), e.pos));
        }
        self.apply_entry(&n, e, file);
    }

    fn apply_parameter(&mut self, e: &ConfigEntry, file: &str, plps: &[Plp], files: &[PlpDecls]) {
        let plp = e.plp.clone().unwrap_or_default();
        let Some(f) = self.plp_index.get(&plp).and_then(|(i, _)| files.get(*i)) else {
            let known: Vec<&str> = plps.iter().map(|p| p.name.as_str()).collect();
            self.diags.push(diag(
                true,
                Code::UnknownPlp,
                file,
                e.pos,
                ModelPath::plp(plp.clone()),
                format!("the configuration names PLP `{plp}`, which is not loaded"),
                plp_core::suggest::hint(&plp, known, "name a PLP of the PLP directory"),
            ));
            return;
        };
        let local = names::normalize_config_name(&e.name);
        let Some(p) = f.parameters.iter().find(|p| p.local == local) else {
            let known: Vec<&str> = f.parameters.iter().map(|p| p.local.as_str()).collect();
            self.diags.push(diag(
                true,
                Code::UnknownParameter,
                file,
                e.pos,
                ModelPath::plp(plp.clone()),
                format!("PLP `{plp}` has no parameter `{local}`"),
                plp_core::suggest::hint(
                    &local,
                    known,
                    "name one of the PLP's parameters (a field `f` of `p` is `p_f`)",
                ),
            ));
            return;
        };
        let target = p.variable.clone();
        self.apply_entry(&target, e, file);
    }

    /// The PLP whose repeat flag `_<plp>_repeat` is `name`, if it can repeat.
    fn repeats(&self, name: &str) -> Option<&str> {
        let plp = name.strip_prefix('_')?.strip_suffix("_repeat")?;
        let (key, (_, repeats)) = self.plp_index.get_key_value(plp)?;
        repeats.then_some(key.as_str())
    }

    fn is_global(&self, name: &str) -> bool {
        self.globals.contains_key(name)
    }

    fn unknown_name(&self, r: &crate::scope::NameRef, file: &str, path: ModelPath) -> Diagnostic {
        let (name, written, pos, element) = (
            r.name.as_str(),
            r.written.as_str(),
            r.pos,
            r.element.as_str(),
        );
        let candidates: Vec<&str> = self.globals.keys().map(String::as_str).collect();
        let shown = if name == written {
            format!("`{name}`")
        } else {
            format!("`{written}` (`{name}`)")
        };
        diag(
            true,
            Code::UnknownName,
            file,
            pos,
            path.field(element.to_string()),
            format!(
                "{shown} in `<{element}>` is not a declared variable, constant, parameter or predicate"
            ),
            plp_core::suggest::hint(
                name,
                candidates,
                "declare it in a PLP's `<variables>` or `<constants>`, or give it in the configuration",
            ),
        )
    }

    /// Checks the names of one PLP (dropping the progress measures and
    /// failure-mode effects that name unknown names), then notes the literals
    /// its variables meet. Its diagnostics, the globals it uses and the
    /// evidence go to `acc`; only reads `self`, so PLPs are checked in
    /// parallel.
    fn check_plp_names(
        &self,
        plp: &mut Plp,
        f: &mut PlpDecls,
        plps: &PlpNames,
        (gate, index): (Option<&WarningGate>, usize),
        acc: &mut NameChecks,
    ) {
        let mut diags: Vec<Diagnostic> = Vec::new();
        let path = ModelPath::plp(plp.name.clone());
        let mut dropped: Vec<usize> = Vec::new();
        let mut dropped_effects: Vec<usize> = Vec::new();
        // Checked once, here: free them now rather than with the file.
        let refs = std::mem::take(&mut f.refs);
        for r in refs {
            if self.is_global(&r.name) {
                acc.used.insert(r.name);
                continue;
            }
            // A lenient name drops the progress measure or the failure
            // mode's effects it appears in, and is a warning: one that
            // cannot be among the warnings kept is counted, not made.
            match r.lenient {
                Some(Lenient::ProgressMeasure(m)) if !dropped.contains(&m) => dropped.push(m),
                Some(Lenient::FailureMode(j)) if !dropped_effects.contains(&j) => {
                    dropped_effects.push(j);
                }
                _ => {}
            }
            if r.lenient.is_some() && gate.is_some_and(|g| !g.admit(Code::UnknownName, index)) {
                acc.omitted.add(Code::UnknownName, 1);
                continue;
            }
            let mut d = self.unknown_name(&r, &f.file, path.clone());
            match r.lenient {
                Some(Lenient::ProgressMeasure(m)) => {
                    d.severity = plp_core::Severity::Warning;
                    d.message = format!("progress measure {} skipped: {}", m + 1, d.message);
                }
                Some(Lenient::FailureMode(j)) => {
                    d.severity = plp_core::Severity::Warning;
                    d.message = format!(
                        "the effects of failure mode `failure_{j}` are kept as documentation only: {}",
                        d.message
                    );
                }
                None => {}
            }
            diags.push(d);
        }
        for m in dropped {
            if let Some(i) = f.measure_ids.iter().position(|x| *x == m) {
                f.measure_ids.remove(i);
                plp.progress_measures.remove(i);
            }
        }
        let modes = match &mut plp.body {
            PlpBody::Achieve(a) => Some(&mut a.failure_modes),
            PlpBody::Maintain(m) => Some(&mut m.failure_modes),
            _ => None,
        };
        if let Some(modes) = modes {
            for j in dropped_effects {
                let name = format!("failure_{j}");
                if let Some(m) = modes.iter_mut().find(|m| m.name == name) {
                    // Taken, not drained: the list's room goes with it.
                    let fx: Vec<String> = std::mem::take(&mut m.effects)
                        .iter()
                        .map(ToString::to_string)
                        .collect();
                    let note = format!("holds after the failure: {}", fx.join(", "));
                    m.doc = if m.doc.is_empty() {
                        note
                    } else {
                        format!("{}: {note}", m.doc)
                    };
                }
            }
        }
        for (m, pos) in &f.module_refs {
            if !self.plp_index.contains_key(m) {
                diags.push(diag(
                    true,
                    Code::UnknownPlp,
                    &f.file,
                    *pos,
                    path.clone().field("module"),
                    format!("concurrent module `{m}` is not a loaded PLP"),
                    plp_core::suggest::hint(
                        m,
                        plps.list.iter().map(String::as_str),
                        "name a PLP of the PLP directory",
                    ),
                ));
            }
        }
        for p in &f.parameters {
            if let Some(g) = self.globals.get(&p.local)
                && g.kind != Kind::Parameter
            {
                diags.push(diag(
                        false,
                        Code::ConflictingDeclaration,
                        &f.file,
                        p.pos,
                        path.clone().field("param"),
                        format!(
                            "parameter `{}` shadows the global `{}`; inside `{}` the name means the parameter `{}`",
                            p.local, p.local, plp.name, p.variable
                        ),
                        "the original tool looked globals up first; rename the parameter or the global to avoid the ambiguity",
                    ));
            }
        }
        if !diags.is_empty() {
            diags.shrink_to_fit();
            acc.diags.push(diags);
        }
        visit::walk_plp(plp, &mut acc.evidence);
    }

    fn check_graph_names(
        &mut self,
        g: &mut GraphFile,
        files: &[PlpDecls],
        plp_names: &PlpNames,
        used: &mut HashSet<String>,
    ) {
        let path = ModelPath::graph(g.graph.name.clone());
        for (p, pos) in &g.plp_refs {
            if !self.plp_index.contains_key(p) {
                self.diags.push(diag(
                    true,
                    Code::UnknownPlp,
                    &g.file,
                    *pos,
                    path.clone().field("run_plp"),
                    format!("`run_plp` names `{p}`, which is not a loaded PLP"),
                    plp_core::suggest::hint(
                        p,
                        plp_names.list.iter().map(String::as_str),
                        "name a PLP of the PLP directory",
                    ),
                ));
            }
        }
        // Short parameter names inside run_plp updates.
        let mut renames: Vec<(String, String, String)> = Vec::new();
        for r in &g.refs {
            if self.is_global(&r.name) {
                if !used.contains(&r.name) {
                    used.insert(r.name.clone());
                }
                continue;
            }
            let short = r.run_plp.as_ref().and_then(|plp| {
                self.plp_index
                    .get(plp)
                    .and_then(|(i, _)| files.get(*i))
                    .and_then(|f| f.parameters.iter().find(|p| p.local == r.name))
                    .map(|p| (plp.clone(), p.variable.clone()))
            });
            match short {
                Some((plp, var)) => {
                    used.insert(var.clone());
                    renames.push((plp, r.name.clone(), var));
                }
                None => {
                    let d = self.unknown_name(r, &g.file, path.clone());
                    self.diags.push(d);
                }
            }
        }
        if renames.is_empty() {
            return;
        }
        for n in &mut g.graph.nodes {
            if let plp_core::model::NodeKind::Launcher { runs, .. } = &mut n.kind {
                for inv in runs {
                    let map: HashMap<&str, &str> = renames
                        .iter()
                        .filter(|(p, _, _)| *p == inv.plp)
                        .map(|(_, s, v)| (s.as_str(), v.as_str()))
                        .collect();
                    if map.is_empty() {
                        continue;
                    }
                    for u in &mut inv.updates {
                        if let Some(v) = map.get(u.target.as_str()) {
                            u.target = (*v).to_string();
                        }
                        u.value = u
                            .value
                            .substitute(&|x| map.get(x).map(|v| Expr::Var((*v).to_string())));
                    }
                }
            }
        }
    }

    fn resolution(&self, evidence_scale: u32) -> Decimal {
        let mut k = 0u32;
        while 10u64
            .checked_pow(k)
            .is_some_and(|p| p < u64::from(self.multiplier))
        {
            k += 1;
        }
        let k = k.max(evidence_scale).min(plp_core::decimal::MAX_SCALE);
        Decimal::new(1, k).unwrap_or(Decimal::ONE)
    }

    fn range_values(
        &self,
        name: &str,
        g: &Global,
        diags: &mut Vec<Diagnostic>,
    ) -> (Option<Value>, Option<Value>) {
        let mut eval = |e: &Expr, file: &str, pos: Pos| -> Option<Value> {
            match e {
                Expr::Bool(b) => Some(Value::Bool(*b)),
                _ => match numbers::eval(e, &|x| self.known_number(x)) {
                    Ok((d, _)) => Some(Value::Num(d)),
                    Err(msg) => {
                        diags.push(diag(
                            true,
                            Code::MissingValue,
                            file,
                            pos,
                            ModelPath::variable(name.to_string()),
                            format!("the range bound `{e}` of `{name}` cannot be computed: {msg}"),
                            "range bounds are literals or arithmetic over constants",
                        ));
                        None
                    }
                },
            }
        };
        let mut lo = g.min.as_ref().map(|v| v.0);
        let mut hi = g.max.as_ref().map(|v| v.0);
        if let Some((r, file, pos)) = &g.range {
            if lo.is_none() {
                lo = eval(&r.lo, file, *pos).map(|v| step(v, r.lo_incl, true));
            }
            if hi.is_none() {
                hi = eval(&r.hi, file, *pos).map(|v| step(v, r.hi_incl, false));
            }
        }
        (lo, hi)
    }

    /// The system's variables and constants, from the globals; their
    /// diagnostics are added after the others.
    fn finish_declarations(
        &mut self,
        ev: &Evidence,
        used: &HashSet<String>,
    ) -> (Vec<Variable>, Vec<Constant>) {
        let mut diags = Vec::new();
        let (vars, consts) = self.declarations(ev, used, &mut diags);
        self.diags.extend(diags);
        (vars, consts)
    }

    /// The variables and constants of the globals, in order; their
    /// diagnostics go to `diags`, global by global. Globals are finished in
    /// parallel when there are many.
    fn declarations(
        &self,
        ev: &Evidence,
        used: &HashSet<String>,
        diags: &mut Vec<Diagnostic>,
    ) -> (Vec<Variable>, Vec<Constant>) {
        let globals: Vec<(&str, &Global)> =
            self.globals.iter().map(|(n, g)| (n.as_str(), g)).collect();
        let sequential = globals.len() < PARALLEL_MIN_GLOBALS;
        // First the type of each variable, then the variables themselves:
        // a type can depend on the types of the variables an assignment
        // reads.
        let type_one = |&(name, g): &(&str, &Global)| {
            let mut ds = Vec::new();
            let t = self.typing(name, g, ev, &mut ds);
            (t, ds)
        };
        let mut typed: Vec<Typed> = if sequential {
            globals.iter().map(type_one).collect()
        } else {
            globals
                .par_iter()
                .with_min_len(PARALLEL_MIN_LEN)
                .map(type_one)
                .collect()
        };
        widen_to_real(&globals, &mut typed, ev);
        let finish = |(&(name, g), (t, mut ds)): (&(&str, &Global), Typed)| {
            let d = self.declaration(name, g, t, used, &mut ds);
            (d, ds)
        };
        let finished: Vec<(Option<Decl>, Vec<Diagnostic>)> = if sequential {
            globals.iter().zip(typed).map(finish).collect()
        } else {
            globals
                .par_iter()
                .zip(typed.into_par_iter())
                .with_min_len(PARALLEL_MIN_LEN)
                .map(finish)
                .collect()
        };
        drop(globals);
        // Room for every variable at once: there may be many.
        let mut vars = Vec::with_capacity(
            finished
                .iter()
                .filter(|(d, _)| matches!(d, Some(Decl::Variable(_))))
                .count(),
        );
        let mut consts = Vec::new();
        for (d, ds) in finished {
            diags.extend(ds);
            match d {
                Some(Decl::Variable(v)) => vars.push(v),
                Some(Decl::Constant(c)) => consts.push(c),
                None => {}
            }
        }
        (vars, consts)
    }

    /// The type and range of variable `name` (`None` for a constant), from
    /// its declaration, configuration and evidence (see the module docs);
    /// the diagnostics of computing its range go to `diags`.
    fn typing(
        &self,
        name: &str,
        g: &Global,
        ev: &Evidence,
        diags: &mut Vec<Diagnostic>,
    ) -> Option<VarTyping> {
        if g.is_constant() {
            return None;
        }
        let (lo, hi) = self.range_values(name, g, diags);
        let init = g.value.as_ref().map(|v| v.0);
        let evidence = ev.numbers.get(name);
        let frac_scale = [lo, hi, init]
            .iter()
            .flatten()
            .filter_map(|v| match v {
                Value::Num(d) => Some(d.scale()),
                Value::Bool(_) => None,
            })
            .chain(evidence.into_iter().flatten().map(|d| d.scale()))
            .max()
            .unwrap_or(0);
        let boolish = |v: &Option<Value>| matches!(v, Some(Value::Bool(_)));
        let ty = match g.ty {
            Some(DeclType::Boolean) => ValueKind::Bool,
            Some(DeclType::Real) => ValueKind::Real,
            Some(DeclType::Integer | DeclType::String) => ValueKind::Int,
            None if g.kind == Kind::Predicate || matches!(g.kind, Kind::Repeat(_)) => {
                ValueKind::Bool
            }
            None if boolish(&lo) || boolish(&hi) || boolish(&init) => ValueKind::Bool,
            None if evidence.is_none()
                && ev.bools.contains(name)
                && lo.is_none()
                && hi.is_none() =>
            {
                ValueKind::Bool
            }
            None if frac_scale > 0 => ValueKind::Real,
            None => ValueKind::Int,
        };
        Some(VarTyping {
            lo,
            hi,
            ty,
            frac_scale,
        })
    }

    /// The variable or constant `name` becomes, if any (see the module
    /// docs), with `typing` from [`Assembler::typing`]; its diagnostics go
    /// to `diags`.
    fn declaration(
        &self,
        name: &str,
        g: &Global,
        typing: Option<VarTyping>,
        used: &HashSet<String>,
        diags: &mut Vec<Diagnostic>,
    ) -> Option<Decl> {
        if g.is_constant() {
            return constant_declaration(name, g, used, diags);
        }
        let typing = typing?;
        let (vt, initial) = match typing.ty {
            ValueKind::Bool => bool_variable(name, g, typing, diags)?,
            ValueKind::Int | ValueKind::Real => self.numeric_variable(name, g, typing, diags)?,
        };
        Some(Decl::Variable(Variable {
            name: name.to_string(),
            ty: vt,
            initial,
            doc: g.doc.clone(),
        }))
    }

    /// The type and initial value of the int or real variable `name`: its
    /// range (by default UPPAAL's `int` range) must hold its value (by
    /// default 0, or the lowest value when 0 is outside), whole for an int.
    fn numeric_variable(
        &self,
        name: &str,
        g: &Global,
        typing: VarTyping,
        diags: &mut Vec<Diagnostic>,
    ) -> Option<(VarType, Value)> {
        let VarTyping {
            lo,
            hi,
            ty,
            frac_scale,
        } = typing;
        let init = g.value.as_ref().map(|v| v.0);
        let num = |v: Option<Value>| -> Result<Option<Decimal>, ()> {
            match v {
                None => Ok(None),
                Some(Value::Num(d)) => Ok(Some(d)),
                Some(Value::Bool(b)) => Ok(Some(Decimal::from(i64::from(b)))),
            }
        };
        let (Ok(lo), Ok(hi), Ok(init)) = (num(lo), num(hi), num(init)) else {
            return None;
        };
        let lo = lo.unwrap_or(Decimal::from(-32768));
        let hi = hi.unwrap_or(Decimal::from(32767));
        if lo > hi {
            out_of_range(
                diags,
                name,
                g,
                &g.min,
                format!("the range of `{name}` is empty ({lo} > {hi})"),
                "the minimum is at most the maximum",
            );
            return None;
        }
        let start = init.unwrap_or(if lo <= Decimal::ZERO && Decimal::ZERO <= hi {
            Decimal::ZERO
        } else {
            lo
        });
        if start < lo || start > hi {
            out_of_range(
                diags,
                name,
                g,
                &g.value,
                format!("the value {start} of `{name}` is outside its range [{lo}, {hi}]"),
                "the original tool clamped such values silently; give a value inside the range, or widen the range",
            );
            return None;
        }
        if ty != ValueKind::Int {
            let resolution = self.resolution(frac_scale);
            return Some((VarType::Real { lo, hi, resolution }, Value::Num(start)));
        }
        match (lo.to_i64(), hi.to_i64()) {
            (Some(l), Some(h)) if start.is_integer() => {
                Some((VarType::Int { lo: l, hi: h }, Value::Num(start)))
            }
            _ => {
                out_of_range(
                    diags,
                    name,
                    g,
                    &g.value,
                    format!(
                        "`{name}` is an integer, but its range or value [{lo}, {hi}] / {start} is not whole"
                    ),
                    "declare it `real`, or use whole numbers",
                );
                None
            }
        }
    }
}

/// The declaration of constant `name`: `None` when it has no value (an
/// error if it is used, else a warning).
fn constant_declaration(
    name: &str,
    g: &Global,
    used: &HashSet<String>,
    diags: &mut Vec<Diagnostic>,
) -> Option<Decl> {
    if let Some(v) = g.const_value {
        return Some(Decl::Constant(Constant {
            name: name.to_string(),
            value: v,
            doc: String::new(),
        }));
    }
    let is_used = used.contains(name);
    diags.push(diag(
        is_used,
        Code::MissingValue,
        &g.file,
        g.pos,
        ModelPath::constant(name.to_string()),
        if is_used {
            format!("constant `{name}` is used but has no value")
        } else {
            format!("constant `{name}` has no value and is not used; it is left out")
        },
        format!("give it a value: `<constant name=\"{name}\" value=\"…\"/>`, or `<variable name=\"{name}\" value=\"…\"/>` in the configuration"),
    ));
    None
}

/// Reports that the value or bound `which` of variable `name` (at its
/// position, else at the global's) is out of place.
fn out_of_range(
    diags: &mut Vec<Diagnostic>,
    name: &str,
    g: &Global,
    which: &Option<(Value, String, Pos)>,
    msg: String,
    help: &str,
) {
    let (f, p) = which
        .as_ref()
        .map(|(_, f, p)| (f.clone(), *p))
        .unwrap_or((g.file.clone(), g.pos));
    diags.push(diag(
        true,
        Code::ValueOutOfRange,
        &f,
        p,
        ModelPath::variable(name.to_string()),
        msg,
        help,
    ));
}

/// The type and initial value of the boolean variable `name`: its value
/// and range must be TRUE, FALSE, 1 or 0 (by default false).
fn bool_variable(
    name: &str,
    g: &Global,
    typing: VarTyping,
    diags: &mut Vec<Diagnostic>,
) -> Option<(VarType, Value)> {
    let init = g.value.as_ref().map(|v| v.0);
    let to_bool = |v: Option<Value>| match v {
        Some(Value::Bool(b)) => Some(Some(b)),
        Some(Value::Num(d)) if d.is_zero() => Some(Some(false)),
        Some(Value::Num(d)) if d == Decimal::ONE => Some(Some(true)),
        Some(Value::Num(_)) => None,
        None => Some(None),
    };
    let Some(b) = to_bool(init) else {
        out_of_range(
            diags,
            name,
            g,
            &g.value,
            format!("`{name}` is boolean; its value must be TRUE, FALSE, 1 or 0"),
            "write TRUE or FALSE",
        );
        return None;
    };
    if to_bool(typing.lo).is_none() || to_bool(typing.hi).is_none() {
        out_of_range(
            diags,
            name,
            g,
            &g.min,
            format!("`{name}` is boolean; its range must be FALSE..TRUE"),
            "write min_value=\"FALSE\" max_value=\"TRUE\"",
        );
        return None;
    }
    Some((VarType::Bool, Value::Bool(b.unwrap_or(false))))
}

/// Evaluates a distribution parameter written as an expression (see the
/// module docs) and sets it; its diagnostics go to `diags`.
fn resolve_pending(
    plp: &mut Plp,
    file: &str,
    p: &PendingParam,
    values: &Values<'_>,
    diags: &mut Vec<Diagnostic>,
) {
    let path = ModelPath::plp(plp.name.clone()).field(p.element.clone());
    let read_vars: std::cell::RefCell<Vec<String>> = std::cell::RefCell::new(Vec::new());
    let lookup = |n: &str| -> Option<Decimal> {
        let &(v, is_var) = values.map.get(n)?;
        if is_var {
            read_vars.borrow_mut().push(n.to_string());
        }
        match v {
            Value::Num(d) => Some(d),
            Value::Bool(b) => Some(Decimal::from(i64::from(b))),
        }
    };
    let value = match numbers::eval(&p.expr, &lookup) {
        Ok((v, exact)) => {
            if !exact {
                diags.push(diag(
                    false,
                    Code::InvalidNumber,
                    file,
                    p.pos,
                    path.clone(),
                    format!("`{}` is not a finite decimal; it is rounded to {v}", p.expr),
                    "use values whose quotient is a finite decimal for an exact result",
                ));
            }
            if p.sqrt {
                match numbers::sqrt(v) {
                    Some((sd, _)) => sd,
                    None => {
                        diags.push(diag(
                            true,
                            Code::InvalidDistribution,
                            file,
                            p.pos,
                            path,
                            format!("the variance `{}` = {v} is negative", p.expr),
                            "a variance is at least 0",
                        ));
                        return;
                    }
                }
            } else {
                v
            }
        }
        Err(msg) => {
            diags.push(diag(true, Code::MissingValue, file, p.pos, path, format!("the distribution parameter `{}` cannot be computed: {msg}", p.expr), "distribution parameters are numbers or arithmetic over constants and configured values"));
            return;
        }
    };
    let read = read_vars.into_inner();
    if !read.is_empty() {
        diags.push(diag(
            false,
            Code::UnsupportedFeature,
            file,
            p.pos,
            path,
            format!("the distribution parameter `{}` reads {}; their initial values give {value}", p.expr, read.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")),
            "the model's distributions have fixed parameters (the original read the variables when the PLP ran); use constants or conditional distributions",
        ));
    }
    if let Some(d) = dist_slot(&mut plp.body, p.field, p.case) {
        set_param(d, p.param, value);
    }
}

/// The values distribution parameters may read: each constant's value and
/// each variable's initial value (`true` for a variable), by name. Empty
/// when no PLP has a parameter to compute.
struct Values<'a> {
    map: HashMap<&'a str, (Value, bool)>,
}

impl<'a> Values<'a> {
    fn new(vars: &'a [Variable], consts: &'a [Constant], files: &[PlpDecls]) -> Values<'a> {
        if files.iter().all(|f| f.pending.is_empty()) {
            return Values {
                map: HashMap::default(),
            };
        }
        let mut map: HashMap<&str, (Value, bool)> =
            plp_core::hash::map_with_capacity(vars.len() + consts.len());
        map.extend(vars.iter().map(|v| (v.name.as_str(), (v.initial, true))));
        // A constant comes first, as a name is looked up among the constants
        // before the variables.
        map.extend(consts.iter().map(|c| (c.name.as_str(), (c.value, false))));
        Values { map }
    }
}

/// Below this many PLPs, the per-PLP passes of assembly run on the calling
/// thread: starting parallel work costs more than it saves.
const PARALLEL_MIN_PLPS: usize = 64;

/// Below this many globals, they are finished on the calling thread.
const PARALLEL_MIN_GLOBALS: usize = 256;

/// A global, finished.
enum Decl {
    Variable(Variable),
    Constant(Constant),
}

/// A global's typing (`None` for a constant) with the diagnostics found
/// computing it.
type Typed = (Option<VarTyping>, Vec<Diagnostic>);

/// What [`Assembler::typing`] found for one variable.
struct VarTyping {
    lo: Option<Value>,
    hi: Option<Value>,
    ty: ValueKind,
    /// The most fractional digits among its range, value and evidence.
    frac_scale: u32,
}

/// A variable of undeclared type that is assigned a value reading a real
/// variable is real too, along chains of assignments: the original tool's
/// examples assign `level - consumed`, with `consumed` declared real, to a
/// parameter configured as `0`. Linear: each variable widens at most once.
fn widen_to_real(globals: &[(&str, &Global)], typed: &mut [Typed], ev: &Evidence) {
    if ev.assigned.is_empty() {
        return;
    }
    let index: HashMap<&str, usize> = globals
        .iter()
        .enumerate()
        .map(|(i, (n, _))| (*n, i))
        .collect();
    // Variable read → the variables assigned values that read it.
    let mut readers: HashMap<usize, Vec<usize>> = HashMap::default();
    for (target, read) in &ev.assigned {
        let Some(&t) = index.get(target.as_str()) else {
            continue;
        };
        for r in read {
            if let Some(&r) = index.get(r.as_str()) {
                readers.entry(r).or_default().push(t);
            }
        }
    }
    let is_real = |t: &Typed| t.0.as_ref().is_some_and(|t| t.ty == ValueKind::Real);
    let mut work: Vec<usize> = (0..typed.len()).filter(|&i| is_real(&typed[i])).collect();
    while let Some(r) = work.pop() {
        for &t in readers.get(&r).into_iter().flatten() {
            if globals[t].1.ty.is_none()
                && let Some(typing) = typed[t].0.as_mut()
                && typing.ty == ValueKind::Int
            {
                typing.ty = ValueKind::Real;
                work.push(t);
            }
        }
    }
}

/// The fewest PLPs (or globals) one parallel job of assembly handles.
const PARALLEL_MIN_LEN: usize = 16;

/// What checking the names of a run of PLPs found, in PLP order.
#[derive(Default)]
struct NameChecks {
    /// The diagnostics of each PLP that has any, in PLP order.
    diags: Vec<Vec<Diagnostic>>,
    /// The global names used.
    used: HashSet<String>,
    /// The literals met by each variable.
    evidence: Evidence,
    /// Warnings not made ([`WarningGate`]).
    omitted: OmittedWarnings,
}

impl NameChecks {
    /// The findings of a run of PLPs followed by those of the next run.
    fn merge(mut self, mut later: NameChecks) -> NameChecks {
        self.diags.append(&mut later.diags);
        if self.used.len() < later.used.len() {
            std::mem::swap(&mut self.used, &mut later.used);
        }
        self.used.extend(later.used);
        self.evidence.append(later.evidence);
        self.omitted.merge(&later.omitted);
        self
    }
}

/// Decides, while PLPs are checked in parallel, which warnings cannot be
/// among the first `per_code` of their code in the final list, so that
/// they are counted instead of made. The final list has the warnings found
/// before the PLP checks, then each PLP's in PLP order; a warning of PLP
/// `i` is left out only when `per_code` warnings of its code are known at
/// earlier places (warnings found before count as place 0, PLP `i` as
/// `i + 1`). Every warning it lets through is made and kept in order, and
/// [`Diagnostics::keep_per_code`] then trims the list exactly.
struct WarningGate {
    per_code: usize,
    /// Per code, the earliest places of the warnings let through, sorted
    /// (at most `per_code` of them).
    earliest: std::sync::Mutex<Vec<(Code, Vec<usize>)>>,
}

impl WarningGate {
    fn new(per_code: usize, before: &Diagnostics) -> WarningGate {
        let gate = WarningGate {
            per_code,
            earliest: std::sync::Mutex::new(Vec::new()),
        };
        for d in before.warnings() {
            gate.note(d.code, 0);
        }
        gate
    }

    /// Whether a warning of `code` found by PLP `plp` can be among the
    /// first `per_code` (it is noted if so).
    fn admit(&self, code: Code, plp: usize) -> bool {
        self.note(code, plp + 1)
    }

    fn note(&self, code: Code, place: usize) -> bool {
        if self.per_code == 0 {
            return false;
        }
        // A poisoned lock only means another check panicked; the places
        // noted are still sound.
        let mut earliest = self
            .earliest
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        let k = match earliest.iter().position(|(c, _)| *c == code) {
            Some(k) => k,
            None => {
                earliest.push((code, Vec::with_capacity(self.per_code)));
                earliest.len() - 1
            }
        };
        let Some((_, places)) = earliest.get_mut(k) else {
            return true;
        };
        if places.len() >= self.per_code
            && places.get(self.per_code - 1).is_some_and(|&p| p < place)
        {
            return false;
        }
        let at = places.partition_point(|&p| p <= place);
        places.insert(at, place);
        places.truncate(self.per_code);
        true
    }
}

/// The loaded PLPs' names, in order, for suggestions.
struct PlpNames {
    list: Vec<String>,
}

/// The kind of value a global holds once its declared or inferred type is
/// known (strings are integers, as in the original tool).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum ValueKind {
    Bool,
    Int,
    Real,
}

fn is_int(t: DeclType) -> bool {
    matches!(t, DeclType::Integer | DeclType::String)
}

/// Moves an excluded bound one step inwards (integers by 1; reals by the
/// smallest step of the literal's scale).
fn step(v: Value, inclusive: bool, lower: bool) -> Value {
    match v {
        Value::Num(d) if !inclusive => {
            let unit = Decimal::new(1, d.scale()).unwrap_or(Decimal::ONE);
            Value::Num(if lower { d + unit } else { d - unit })
        }
        other => other,
    }
}

/// A range covering `possible_value`s that are literals.
fn values_range(values: &[Expr]) -> Option<RangeDecl> {
    let nums: Vec<Decimal> = values
        .iter()
        .filter_map(|e| match e {
            Expr::Num(d) => Some(*d),
            _ => None,
        })
        .collect();
    if nums.len() != values.len() || nums.is_empty() {
        return None;
    }
    let lo = nums.iter().min().copied()?;
    let hi = nums.iter().max().copied()?;
    Some(RangeDecl {
        lo: Expr::Num(lo),
        lo_incl: true,
        hi: Expr::Num(hi),
        hi_incl: true,
    })
}

fn dist_slot(
    body: &mut PlpBody,
    field: DistField,
    case: Option<usize>,
) -> Option<&mut Distribution> {
    let given: &mut Given<Distribution> = match (body, field) {
        (PlpBody::Achieve(a), DistField::RuntimeSuccess) => &mut a.runtime_success,
        (PlpBody::Achieve(a), DistField::RuntimeFailure) => a.runtime_failure.as_mut()?,
        (PlpBody::Maintain(m), DistField::RuntimeSuccess) => &mut m.runtime_success,
        (PlpBody::Maintain(m), DistField::RuntimeFailure) => m.runtime_failure.as_mut()?,
        (PlpBody::Maintain(m), DistField::TimeUntilTrue) => match &mut m.initially {
            Initially::After(g) => g,
            Initially::True => return None,
        },
        (PlpBody::Observe(o), DistField::RuntimeSuccess) => &mut o.runtime_success,
        (PlpBody::Observe(o), DistField::RuntimeFailure) => o.runtime_failure.as_mut()?,
        _ => return None,
    };
    match (given, case) {
        (Given::Always(d), None) => Some(d),
        (Given::Cases(cs), Some(i)) => cs.get_mut(i).map(|c| &mut c.then),
        _ => None,
    }
}

fn set_param(d: &mut Distribution, index: usize, v: Decimal) {
    match (d, index) {
        (Distribution::Uniform { lo, .. }, 0) => *lo = v,
        (Distribution::Uniform { hi, .. }, 1) => *hi = v,
        (Distribution::Normal { mean, .. }, 0) => *mean = v,
        (Distribution::Normal { sd, .. }, 1) => *sd = v,
        (Distribution::Gamma { shape, .. }, 0) => *shape = v,
        (Distribution::Gamma { scale, .. }, 1) => *scale = v,
        (Distribution::Exponential { rate }, 0) => *rate = v,
        (Distribution::LogNormal { mu, .. }, 0) => *mu = v,
        (Distribution::LogNormal { sigma, .. }, 1) => *sigma = v,
        (Distribution::Constant { value }, 0) => *value = v,
        _ => {}
    }
}

/// Literals compared with or assigned to each variable. Only looked up by
/// name, never iterated: the order of the maps does not show in the system.
#[derive(Default)]
struct Evidence {
    /// The numbers each variable meets.
    numbers: HashMap<String, Vec<Decimal>>,
    /// The variables that meet `true` or `false`.
    bools: HashSet<String>,
    /// Assignment target → the variables its assigned values read.
    assigned: HashMap<String, Vec<String>>,
}

impl Evidence {
    fn note(&mut self, var: &str, value: &Expr) {
        match value {
            Expr::Num(d) => match self.numbers.get_mut(var) {
                Some(ds) => ds.push(*d),
                None => {
                    self.numbers.insert(var.to_string(), vec![*d]);
                }
            },
            Expr::Bool(_) if !self.bools.contains(var) => {
                self.bools.insert(var.to_string());
            }
            _ => {}
        }
    }

    /// Adds what `later` noted (only the largest scale and the presence of
    /// a variable's numbers are read, so their order does not matter).
    fn append(&mut self, mut later: Evidence) {
        if self.numbers.len() < later.numbers.len() {
            std::mem::swap(&mut self.numbers, &mut later.numbers);
        }
        for (var, ds) in later.numbers {
            self.numbers.entry(var).or_default().extend(ds);
        }
        if self.bools.len() < later.bools.len() {
            std::mem::swap(&mut self.bools, &mut later.bools);
        }
        self.bools.extend(later.bools);
        for (target, read) in later.assigned {
            self.assigned.entry(target).or_default().extend(read);
        }
    }
}

impl Visitor for Evidence {
    fn expr(&mut self, e: &mut Expr) {
        if let Expr::Binary { op, lhs, rhs } = e
            && op.is_comparison()
        {
            match (&**lhs, &**rhs) {
                (Expr::Var(v), lit) | (lit, Expr::Var(v)) => self.note(v, lit),
                _ => {}
            }
        }
    }
    fn assignment(&mut self, a: &mut Assignment) {
        self.note(&a.target, &a.value);
        let read = a.value.names();
        if !read.is_empty() {
            let list = match self.assigned.get_mut(&a.target) {
                Some(list) => list,
                None => self.assigned.entry(a.target.clone()).or_default(),
            };
            list.extend(read.into_iter().map(str::to_string));
        }
    }
}

/// Rewrites 0/1 compared with or assigned to a boolean variable as
/// false/true, and TRUE/FALSE compared with or assigned to a numeric
/// variable or constant as 1/0 (the original tool's examples compare parameters configured as
/// numbers with TRUE; it never evaluated conditions, so it did not notice).
struct Coerce<'a> {
    bools: &'a HashSet<&'a str>,
    numbers: &'a HashSet<&'a str>,
    /// The numeric names compared with TRUE/FALSE, once each, in order.
    truths: Vec<String>,
}

impl<'a> Coerce<'a> {
    fn new(bools: &'a HashSet<&'a str>, numbers: &'a HashSet<&'a str>) -> Coerce<'a> {
        Coerce {
            bools,
            numbers,
            truths: Vec::new(),
        }
    }

    /// `TRUE`/`FALSE` on the other side of a comparison with `var`, as 1/0.
    fn truth_as_number(&mut self, var: &str, other: &mut Expr) {
        if let Expr::Bool(b) = *other
            && self.numbers.contains(var)
        {
            *other = Expr::Num(Decimal::from(i64::from(b)));
            if !self.truths.iter().any(|t| t == var) {
                self.truths.push(var.to_string());
            }
        }
    }
}

/// The warning for [`Coerce`]'s TRUE/FALSE read as 1/0.
fn truth_compared_with_number(var: &str, file: &str, pos: Pos, path: ModelPath) -> Diagnostic {
    diag(
        false,
        Code::TypeMismatch,
        file,
        pos,
        path,
        format!(
            "`{var}` is a number but is compared with or assigned TRUE or FALSE; they are read as 1 and 0"
        ),
        format!(
            "compare `{var}` with a number, or make it boolean (`type=\"boolean\"`, or a TRUE/FALSE value in the configuration)"
        ),
    )
}

fn as_bool(e: &Expr) -> Option<bool> {
    match e {
        Expr::Num(d) if d.is_zero() => Some(false),
        Expr::Num(d) if *d == Decimal::ONE => Some(true),
        _ => None,
    }
}

impl Visitor for Coerce<'_> {
    fn expr(&mut self, e: &mut Expr) {
        if let Expr::Binary {
            op: BinOp::Eq | BinOp::Ne,
            lhs,
            rhs,
        } = e
        {
            let lb = matches!(&**lhs, Expr::Var(v) if self.bools.contains(v.as_str()));
            let rb = matches!(&**rhs, Expr::Var(v) if self.bools.contains(v.as_str()));
            if lb && let Some(b) = as_bool(rhs) {
                **rhs = Expr::Bool(b);
            }
            if rb && let Some(b) = as_bool(lhs) {
                **lhs = Expr::Bool(b);
            }
            if let Expr::Var(v) = &**lhs {
                self.truth_as_number(v, rhs);
            }
            if let Expr::Var(v) = &**rhs {
                self.truth_as_number(v, lhs);
            }
        }
    }
    fn assignment(&mut self, a: &mut Assignment) {
        if self.bools.contains(a.target.as_str())
            && let Some(b) = as_bool(&a.value)
        {
            a.value = Expr::Bool(b);
        }
        self.truth_as_number(&a.target, &mut a.value);
    }
}
