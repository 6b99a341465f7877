//! Writers of the paper's two benchmark families in the original tool's XML
//! format, so that the original Java tool and ours run on identical inputs.
//!
//! [`write_tree`] does what the original `create_tree.py` does for the
//! "comprehensive test", [`write_sequence`] what `multiply_ptas.py` does for
//! the "scalability test": a directory with
//!
//! - `plps/<name>.xml`, one PLP document per PLP: a copy of the generator's
//!   per-copy template (`plps/achieve_true_xml`, `achieve_false_xml`,
//!   `maintain_xml`, `observe_xml`; `move_forward_xml`) with the names and
//!   counters filled in exactly as the original scripts fill them in (UTF-8
//!   with a byte-order mark, like the templates);
//! - `control_graph.xml` and `configurations.xml`, in the layout of the
//!   example folders' files.
//!
//! For size 1 the output is byte for byte the files committed in
//! `Examples/example_comprehensive_test` and `Examples/example_scalability_test`
//! (only line endings differ: we write `\n`, the committed files mix in a few
//! `\r`). The systems are the ones [`plp_core::reference::benchmarks::tree`]
//! and [`plp_core::reference::benchmarks::sequence`] build, with the same PLP
//! and node names in the same order.
//!
//! Writing streams through [`BufWriter`]s and takes time linear in the size:
//! no document is held in memory, only the list of tree leaves.
//!
//! ```no_run
//! let out = plp_xml::generate::write_sequence(700, "bench/sequence_700")?;
//! assert_eq!(out.plp_files, 700);
//! let p = plp_xml::load_project(&out.plp_dir, &out.control_graph, &out.configurations)?;
//! assert_eq!(p.system.plps.len(), 700);
//! # Ok::<(), plp_core::Diagnostics>(())
//! ```

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use plp_core::diagnostic::{Code, Diagnostic, Diagnostics, ModelPath, SourceLocation};
use plp_core::reference::benchmarks::{MAX_SEQUENCE_LENGTH, MAX_TREE_HEIGHT};

/// The byte-order mark every file of the original examples starts with.
const BOM: &str = "\u{feff}";

/// What a generator wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Generated {
    /// The directory of PLP documents (`<dir>/plps`).
    pub plp_dir: PathBuf,
    /// The control graph (`<dir>/control_graph.xml`).
    pub control_graph: PathBuf,
    /// The configuration (`<dir>/configurations.xml`).
    pub configurations: PathBuf,
    /// How many PLP documents were written.
    pub plp_files: usize,
    /// How many control nodes the graph has.
    pub nodes: usize,
    /// How many stale PLP copies of an earlier run were removed first.
    pub removed: usize,
}

/// Writes the probability tree of height `h` (the "comprehensive test") into
/// `dir`, as
/// `create_tree.py <dir>/control_graph.xml <dir>/configurations.xml <dir>/plps <h>`
/// does: 4·2^h PLP documents, a graph of 7·2^h − 1 nodes,
/// and the configuration (multiplier 10, 10 observe samples, 5 intervals; per
/// leaf the maintain variables, FALSE in FALSE..TRUE, and the observed
/// parameter's range FALSE..TRUE; `direction` = 0 and `collision_alert` =
/// FALSE).
///
/// The names and counters are those of
/// [`benchmarks::tree`](plp_core::reference::benchmarks::tree), which documents
/// them. `h = 0` writes a single leaf whose `node_concurrent_00000000` is the
/// root, like the builder (the original script writes no graph then).
///
/// `dir` and `dir/plps` are created if missing. As the original script does,
/// PLP copies of an earlier run (`plps/achieve_true_0*.xml`, …, and
/// `plps/move_forward_0*.xml`, so that the directory holds one system) are
/// removed first; other files are left alone.
///
/// # Errors
/// A [`Code::TooLarge`] diagnostic when `h` exceeds
/// [`MAX_TREE_HEIGHT`]; a [`Code::Io`] one when a file cannot be written or
/// removed.
pub fn write_tree(h: u32, dir: impl AsRef<Path>) -> Result<Generated, Diagnostics> {
    if h > MAX_TREE_HEIGHT {
        return Err(too_large(
            format!("a probability tree of height {h} is too large to generate"),
            format!("use a height of at most {MAX_TREE_HEIGHT}"),
        ));
    }
    let mut out = prepare(dir.as_ref())?;

    // The graph: the probability nodes depth first, then the leaves' nodes.
    let mut graph = Writer::create(&out.control_graph)?;
    let mut leaves = Vec::with_capacity(1usize << h);
    let mut free = 1u64;
    let root = if h == 0 {
        leaves.push(0);
        counter("node_concurrent", 0)
    } else {
        counter("node_probability", 0)
    };
    graph.io(|w| write!(w, "{BOM}{GRAPH_HEAD}<root root_name=\"{root}\"/>\n\n"))?;
    if h > 0 {
        probability_nodes(&mut graph, h, 0, &mut free, &mut leaves)?;
    }
    let bases: Vec<u64> = (0..leaves.len() as u64).map(|j| free + 9 * j).collect();
    for (&leaf, &k) in leaves.iter().zip(&bases) {
        graph.io(|w| write_leaf_nodes(w, leaf, k))?;
    }
    graph.io(|w| w.write_all(b"</control_graph>\n"))?;
    graph.finish()?;
    out.nodes = leaves.len().saturating_sub(1) + 6 * leaves.len();

    // The configuration.
    let mut config = Writer::create(&out.configurations)?;
    config.io(|w| write_tree_configuration(w, &bases))?;
    config.finish()?;

    // The PLPs, four per leaf.
    for &k in &bases {
        let maintain = counter("maintain", k + 1);
        let module = format!("    <module name=\"{maintain}\" concurrency_type=\"parallel\"/>\n");
        let observe_k = format!("{:08}", k + 3);
        let observe = format!("observe_{observe_k}");
        let maintain_k = format!("{:08}", k + 1);
        out.plp_file(&maintain, |w| write_maintain(w, &maintain, &maintain_k))?;
        out.plp_file(&observe, |w| write_observe(w, &observe, &observe_k))?;
        for (name, goal_value, success, failure) in [
            (counter("achieve_true", k + 7), "0", "0.9", "0.1"),
            (counter("achieve_false", k + 8), "1", "0.999", "0.001"),
        ] {
            let a = Achieve {
                name: &name,
                glue: "",
                modules: &module,
                goal_key: "direction_left",
                goal_var: "direction",
                goal_value,
                success,
                failure,
            };
            out.plp_file(&name, |w| write_achieve(w, &a))?;
        }
    }
    Ok(out)
}

/// Writes one launcher running `n` PLPs in sequence (the "scalability test")
/// into `dir`, as
/// `multiply_ptas.py <dir>/control_graph.xml <dir>/plps/move_forward_xml <n>`
/// does: `plps/move_forward_00001.xml` …
/// `move_forward_<n>.xml` (5-digit counters), the root `node_sequential_00001`
/// running them in order, and the configuration (multiplier 1000, 10 observe
/// samples, 5 intervals, `moved` = 0).
///
/// The names are those of
/// [`benchmarks::sequence`](plp_core::reference::benchmarks::sequence).
/// Directories and stale copies are handled as by [`write_tree`].
///
/// # Errors
/// A [`Code::EmptyNode`] diagnostic for `n = 0`, a [`Code::TooLarge`] one
/// above [`MAX_SEQUENCE_LENGTH`], a [`Code::Io`] one when a file cannot be
/// written or removed.
pub fn write_sequence(n: u32, dir: impl AsRef<Path>) -> Result<Generated, Diagnostics> {
    if n == 0 {
        return Err(
            Diagnostic::error(Code::EmptyNode, "a sequence of 0 PLPs runs nothing")
                .at(ModelPath::root())
                .with_help("use a length of at least 1")
                .into(),
        );
    }
    if n > MAX_SEQUENCE_LENGTH {
        return Err(too_large(
            format!("a sequence of {n} PLPs is too large to generate"),
            format!("use a length of at most {MAX_SEQUENCE_LENGTH}"),
        ));
    }
    let mut out = prepare(dir.as_ref())?;

    let mut graph = Writer::create(&out.control_graph)?;
    graph.io(|w| {
        write!(
            w,
            "{BOM}{GRAPH_HEAD}<root root_name=\"node_sequential_00001\"/>\r<node_sequential   node_name=\"node_sequential_00001\" start_policy=\"any_predecessor_done\" next_node_name=\"\">\n"
        )?;
        for i in 1..=n {
            writeln!(
                w,
                "    <run_plp plp_name=\"move_forward_{i:05}\" wait_time=\"0\"></run_plp>"
            )?;
        }
        w.write_all(b"</node_sequential>\n</control_graph>\n")
    })?;
    graph.finish()?;
    out.nodes = 1;

    let mut config = Writer::create(&out.configurations)?;
    config.io(|w| {
        write!(
            w,
            "{BOM}{CONFIG_HEAD}{}\n<variable  name=\"moved\"                         value=\"0\"   />\n\n\n</configurations>\n",
            settings(1000)
        )
    })?;
    config.finish()?;

    for i in 1..=n {
        let name = format!("move_forward_{i:05}");
        let a = Achieve {
            name: &name,
            glue: "move_forward_glue.xml",
            modules: "",
            goal_key: "moved",
            goal_var: "moved",
            goal_value: "TRUE",
            success: "0.999",
            failure: "0.001",
        };
        out.plp_file(&name, |w| write_achieve(w, &a))?;
    }
    Ok(out)
}

/// The control graph's document head, up to the `root` element.
const GRAPH_HEAD: &str = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n\n<control_graph\nxmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\nxsi:schemaLocation=\"control_graph.xsd\">\n\n";

/// The configuration's document head, up to the settings.
const CONFIG_HEAD: &str = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n\n<configurations\nxmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\nxsi:schemaLocation=\"configurations.xsd\">\n\n";

/// The three settings lines, with the precision multiplier.
fn settings(multiplier: u32) -> String {
    format!(
        "<setting   name=\"precision_multiplier_for_numbers_and_time\"          value=\"{multiplier}\"/>\n<setting   name=\"observe_variable_samples\"                           value=\"10\"/>\n<setting   name=\"run_time_amount_of_intervals_for_discretization\"    value=\"5\"/>\n"
    )
}

/// `prefix_<i>` with the tree's 8-digit counter.
fn counter(prefix: &str, i: u64) -> String {
    format!("{prefix}_{i:08}")
}

fn too_large(message: String, help: String) -> Diagnostics {
    Diagnostic::error(Code::TooLarge, message)
        .at(ModelPath::root())
        .with_help(help)
        .into()
}

fn io_error(path: &Path, what: &str, e: &io::Error) -> Diagnostics {
    Diagnostic::error(Code::Io, format!("cannot {what} `{}`: {e}", path.display()))
        .in_file(SourceLocation {
            file: path.display().to_string(),
            line: 1,
            column: 1,
        })
        .with_help("check that the directory exists, is writable and has space left")
        .into()
}

/// Creates `dir/plps`, removes stale copies, and names the three inputs.
fn prepare(dir: &Path) -> Result<Generated, Diagnostics> {
    let plp_dir = dir.join("plps");
    fs::create_dir_all(&plp_dir).map_err(|e| io_error(&plp_dir, "create", &e))?;
    let mut removed = 0;
    let entries = fs::read_dir(&plp_dir).map_err(|e| io_error(&plp_dir, "list", &e))?;
    for entry in entries {
        let entry = entry.map_err(|e| io_error(&plp_dir, "list", &e))?;
        let is_copy = entry.file_name().to_str().is_some_and(is_generated_copy);
        if is_copy && entry.file_type().is_ok_and(|t| t.is_file()) {
            let path = entry.path();
            fs::remove_file(&path).map_err(|e| io_error(&path, "remove", &e))?;
            removed += 1;
        }
    }
    Ok(Generated {
        control_graph: dir.join("control_graph.xml"),
        configurations: dir.join("configurations.xml"),
        plp_dir,
        plp_files: 0,
        nodes: 0,
        removed,
    })
}

/// Whether a file name is one the generators write: a family prefix, a
/// counter starting with `0`, `.xml` (the patterns `create_tree.py` deletes,
/// and the sequence's copies).
fn is_generated_copy(file: &str) -> bool {
    let Some(stem) = file.strip_suffix(".xml") else {
        return false;
    };
    [
        "achieve_true_",
        "achieve_false_",
        "maintain_",
        "observe_",
        "move_forward_",
    ]
    .iter()
    .filter_map(|p| stem.strip_prefix(p))
    .any(|digits| digits.starts_with('0') && digits.bytes().all(|b| b.is_ascii_digit()))
}

impl Generated {
    /// Writes `plps/<name>.xml` with `body`.
    fn plp_file(
        &mut self,
        name: &str,
        body: impl FnOnce(&mut BufWriter<File>) -> io::Result<()>,
    ) -> Result<(), Diagnostics> {
        let mut w = Writer::create(&self.plp_dir.join(format!("{name}.xml")))?;
        w.io(body)?;
        w.finish()?;
        self.plp_files += 1;
        Ok(())
    }
}

/// A buffered output file that reports errors with its path.
struct Writer {
    path: PathBuf,
    out: BufWriter<File>,
}

impl Writer {
    fn create(path: &Path) -> Result<Writer, Diagnostics> {
        let file = File::create(path).map_err(|e| io_error(path, "create", &e))?;
        Ok(Writer {
            path: path.to_path_buf(),
            out: BufWriter::with_capacity(16 * 1024, file),
        })
    }

    fn io(
        &mut self,
        f: impl FnOnce(&mut BufWriter<File>) -> io::Result<()>,
    ) -> Result<(), Diagnostics> {
        f(&mut self.out).map_err(|e| io_error(&self.path, "write", &e))
    }

    fn finish(mut self) -> Result<(), Diagnostics> {
        self.out
            .flush()
            .map_err(|e| io_error(&self.path, "write", &e))
    }
}

/// `create_probability_tree`: the probability node `index` of height
/// `depth`, its two children's counters reserved, then its subtrees left to
/// right (depth first). The bottom level's children are the leaves.
fn probability_nodes(
    graph: &mut Writer,
    depth: u32,
    index: u64,
    free: &mut u64,
    leaves: &mut Vec<u64>,
) -> Result<(), Diagnostics> {
    let (left, right) = (*free, *free + 1);
    *free += 2;
    let child = if depth == 1 {
        leaves.extend([left, right]);
        "node_concurrent"
    } else {
        "node_probability"
    };
    graph.io(|w| {
        write!(
            w,
            "<node_probability node_name=\"node_probability_{index:08}\" start_policy=\"any_predecessor_done\" wait_time=\"0\">\n\t<probability_for_successor_node probability=\"0.5\" node_name=\"{child}_{left:08}\"/>\n\t<probability_for_successor_node probability=\"0.5\" node_name=\"{child}_{right:08}\"/>\n</node_probability>\n"
        )
    })?;
    if depth > 1 {
        probability_nodes(graph, depth - 1, left, free, leaves)?;
        probability_nodes(graph, depth - 1, right, free, leaves)?;
    }
    Ok(())
}

/// The six nodes of one leaf (the paper's Fig. 6), counters from `k`.
fn write_leaf_nodes(w: &mut impl Write, leaf: u64, k: u64) -> io::Result<()> {
    let [
        maintain_node,
        maintain,
        observe_node,
        observe,
        condition,
        true_node,
        false_node,
        achieve_true,
        achieve_false,
    ] = [0, 1, 2, 3, 4, 5, 6, 7, 8].map(|d| format!("{:08}", k + d));
    write!(
        w,
        r#"<node_concurrent   node_name="node_concurrent_{leaf:08}" start_policy="any_predecessor_done">
	<run_node node_name="node_sequential_maintain_{maintain_node}"/>
	<run_node node_name="node_sequential_observe_{observe_node}"/>
</node_concurrent>
<node_sequential   node_name="node_sequential_maintain_{maintain_node}" start_policy="any_predecessor_done" next_node_name="">
	<run_plp plp_name="maintain_{maintain}" wait_time="0"></run_plp>
</node_sequential>
<node_sequential   node_name="node_sequential_observe_{observe_node}" start_policy="any_predecessor_done" next_node_name="node_condition_{condition}">
	<run_plp plp_name="observe_{observe}" wait_time="0"></run_plp>
</node_sequential>
<node_condition   node_name="node_condition_{condition}" start_policy="any_predecessor_done">
	<run_node node_name="node_sequential_achieve_true_{true_node}">
		<preconditions>
			<formula_condition key_description="true == observe_goal_{observe}">
				<expression value="_observe_{observe}_observe_goal_{observe}" />
				<operator type="="/>
				<expression value="TRUE" />
			</formula_condition>
		</preconditions>
	</run_node>
	<run_node node_name="node_sequential_achieve_false_{false_node}">
		<preconditions>
			<formula_condition key_description="false == observe_goal_{observe}">
				<expression value="_observe_{observe}_observe_goal_{observe}" />
				<operator type="="/>
				<expression value="FALSE" />
			</formula_condition>
		</preconditions>
	</run_node>
</node_condition>
<node_sequential   node_name="node_sequential_achieve_true_{true_node}" start_policy="any_predecessor_done" next_node_name="">
	<run_plp plp_name="achieve_true_{achieve_true}" wait_time="0"></run_plp>
</node_sequential>
<node_sequential   node_name="node_sequential_achieve_false_{false_node}" start_policy="any_predecessor_done" next_node_name="">
	<run_plp plp_name="achieve_false_{achieve_false}" wait_time="0"></run_plp>
</node_sequential>"#
    )
}

/// The tree's configuration: settings, per leaf the maintain variables, the
/// shared variables, per leaf the observed parameter's range.
fn write_tree_configuration(w: &mut impl Write, bases: &[u64]) -> io::Result<()> {
    writeln!(w, "{BOM}{CONFIG_HEAD}{}", settings(10))?;
    for &k in bases {
        let m = k + 1;
        write!(
            w,
            r#"<variable name="maintain_termination_success_{m:08}"    min_value="FALSE"   max_value="TRUE"  value="FALSE"   />
<variable name="maintain_termination_failure_{m:08}"    min_value="FALSE"   max_value="TRUE"  value="FALSE"   />
<variable name="maintaining_{m:08}"                     min_value="FALSE"   max_value="TRUE"  value="FALSE"   />
"#
        )?;
    }
    w.write_all(
        br#"<variable name="direction"        value="0"   />
<variable name="collision_alert" min_value="FALSE"   max_value="TRUE"  value="FALSE"   />
"#,
    )?;
    for &k in bases {
        let o = k + 3;
        writeln!(
            w,
            r#"<parameter plp_name="observe_{o:08}" name="observe_goal_{o:08}" min_value="FALSE"   max_value="TRUE"  />"#
        )?;
    }
    w.write_all(b"</configurations>\n")
}

/// An achieve PLP: the achieve templates of both families differ only in
/// these fields.
struct Achieve<'a> {
    name: &'a str,
    glue: &'a str,
    /// The `concurrent_modules` content: one `module` line, or nothing.
    modules: &'a str,
    goal_key: &'a str,
    goal_var: &'a str,
    goal_value: &'a str,
    success: &'a str,
    failure: &'a str,
}

/// `achieve_true_xml` / `achieve_false_xml` / `move_forward_xml` with the
/// fields of `a` filled in.
fn write_achieve(w: &mut impl Write, a: &Achieve<'_>) -> io::Result<()> {
    let Achieve {
        name,
        glue,
        modules,
        goal_key,
        goal_var,
        goal_value,
        success,
        failure,
    } = a;
    write!(
        w,
        r#"{BOM}<?xml version="1.0" encoding="utf-8"?>
<plps:achieve_plp name="{name}" version="1.0" glue_file_location="{glue}"
	xmlns:plps="PLP-schemas"
	xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
	xsi:schemaLocation="PLP-schemas AchievePLP_schema.xsd">

  <parameters>
    <execution_parameters>
    </execution_parameters>

    <input_parameters>
    </input_parameters>

    <output_parameters>
    </output_parameters>

    <non_observable>
    </non_observable>
    
  </parameters>

  <variables>
  </variables>

  <constants>
  </constants>

  <required_resources>
  </required_resources>

  <preconditions>
  </preconditions>

  <concurrency_conditions>
  </concurrency_conditions>

  <concurrent_modules>
{modules}  </concurrent_modules>

  <side_effects>
  </side_effects>

  <progress_measures>
  </progress_measures>

  <achievement_goal>
      <formula_condition key_description="{goal_key}">
        <expression value="{goal_var}"/>
        <operator type="="/>
        <expression value="{goal_value}"/>
      </formula_condition>
  </achievement_goal>
  
  <!--success_termination_condition>
  </success_termination_condition-->


  <success_probability>
    <conditional_probability>
      <formula_condition key_description="can_move">
        <expression value="TRUE"/>
        <operator type="="/>
        <expression value="TRUE"/>
      </formula_condition>
      <probability value="{success}" />
    </conditional_probability>
    
  </success_probability>

  <runtime_given_success>
    <distribution>
      <uniform>
        <lower_bound value="1" />
        <upper_bound value="2" />
      </uniform>
    </distribution>
    <!--distribution>
      <uniform>
        <lower_bound value="(linear_distance/req_linear_speed) + (angular_distance/req_angular_speed) - timeOffset"/>
        <upper_bound value="(linear_distance/req_linear_speed) + (angular_distance/req_angular_speed) + timeOffset"/>
      </uniform>
    </distribution-->
  </runtime_given_success>

  <failure_modes>
    <failure_mode>
      <formula_condition key_description="has_collision">
        <expression value="collision_alert"/>
        <operator type="="/>
        <expression value="TRUE"/>
      </formula_condition>

      <conditional_probability>
        <formula_condition key_description="clear_path">
          <expression value="TRUE"/>
          <operator type="="/>
          <expression value="TRUE"/>
        </formula_condition>
        <probability value="{failure}"/>
      </conditional_probability>
    </failure_mode>
  </failure_modes>
  
  
  <runtime_given_failure>
    <distribution>
      <uniform>
        <lower_bound value="0" />
        <upper_bound value="1" />
      </uniform>
    </distribution>
  </runtime_given_failure>
  

  
</plps:achieve_plp>
"#
    )
}

/// `maintain_xml` for the PLP `maintain_<k>` (counter `k` already formatted).
fn write_maintain(w: &mut impl Write, name: &str, k: &str) -> io::Result<()> {
    write!(
        w,
        r#"{BOM}<?xml version="1.1" encoding="utf-8"?>
<plps:maintain_plp name="{name}" version="1.0" glue_file_location=""
  xmlns:plps="PLP-schemas"
  xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
  xsi:schemaLocation="PLP-schemas MaintainPLP_schema.xsd">
  
  <parameters>
  </parameters>

  <variables>
    <var name="maintaining_{k}"                        type="boolean"/>
    <var name="maintain_termination_success_{k}"       type="boolean"/>
    <var name="maintain_termination_failure_{k}"       type="boolean"/>
  </variables>

  <constants>
  </constants>

  <required_resources>
  </required_resources>

  <preconditions>
  </preconditions>

  <concurrency_conditions>
  </concurrency_conditions>

  <concurrent_modules>
  </concurrent_modules>

  <side_effects>
  </side_effects>

  <progress_measures>
  </progress_measures>

  <maintained_condition>
    <formula_condition key_description="maintaining_{k}">
      <expression value="maintaining_{k}" />
      <operator type="=" />
      <expression value="TRUE" />
    </formula_condition>
    
    <initially_true />
  </maintained_condition>

  <success_termination_condition>
    <formula_condition key_description="maintain_termination_success_{k}">
      <expression value="maintain_termination_success_{k}" />
      <operator type="=" />
      <expression value="TRUE" />
    </formula_condition>
  </success_termination_condition>

  <failure_termination_conditions>
    <formula_condition key_description="maintain_termination_success_{k}">
      <expression value="maintain_termination_failure_{k}" />
      <operator type="=" />
      <expression value="TRUE" />
    </formula_condition>
  </failure_termination_conditions>

  <success_probability>
  </success_probability>

  <runtime_given_success>
    <distribution>
        <uniform>
        <lower_bound value="4.2" />
        <upper_bound value="5" />
      </uniform>
    </distribution>
  </runtime_given_success>
    
  <failure_modes>
  </failure_modes>

  <runtime_given_failure>
  </runtime_given_failure>
  
</plps:maintain_plp>
"#
    )
}

/// `observe_xml` for the PLP `observe_<k>` (counter `k` already formatted).
fn write_observe(w: &mut impl Write, name: &str, k: &str) -> io::Result<()> {
    write!(
        w,
        r#"{BOM}<?xml version="1.0" encoding="utf-8"?>

<plps:observe_plp name="{name}" version="1.0" glue_file_location=""
	xmlns:plps="PLP-schemas"
	xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
	xsi:schemaLocation="PLP-schemas ObservePLP_schema.xsd">

  <parameters>
    <execution_parameters>
    </execution_parameters>

    <input_parameters>
    </input_parameters>

    <output_parameters>
      <param name="observe_goal_{k}"/>
    </output_parameters>

    <non_observable>
    </non_observable>
  </parameters>

  <variables>
  </variables>

  <constants>
  </constants>

  <required_resources>
  </required_resources>

  <preconditions>
  </preconditions>

  <concurrency_conditions>
  </concurrency_conditions>

  <concurrent_modules>
  </concurrent_modules>

  <side_effects>
  </side_effects>

  <progress_measures>
  </progress_measures>
  
  <observation_goal_parameter>
    <param name="observe_goal_{k}"/>
  </observation_goal_parameter>
  
  <failure_to_observe_probability>
  </failure_to_observe_probability>
  
  <failure_termination_condition>
  </failure_termination_condition>
  
  <correct_param_observation_probability>
    <probability_given_observed_value>
      <probability value="1" />
    </probability_given_observed_value>
  </correct_param_observation_probability>
  
  <runtime_given_success>
    <distribution>
      <uniform>
        <lower_bound value="1" />
        <upper_bound value="2" />
      </uniform>
    </distribution>
  </runtime_given_success>

  <runtime_given_failure>
  </runtime_given_failure>
 
 
</plps:observe_plp>
"#
    )
}
