//! `plp gen`: write the paper's benchmark families in the original tool's
//! XML format, so that the original Java tool and `plp compile` can be run on
//! identical inputs.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Subcommand};
use plp::Diagnostics;
use plp::xml::generate::{self, Generated};

/// `plp gen`.
#[derive(Args, Debug)]
pub struct GenArgs {
    #[command(subcommand)]
    pub family: Family,
}

/// Which benchmark family to write.
#[derive(Subcommand, Debug)]
pub enum Family {
    /// The probability tree of height H ("comprehensive test", what
    /// `create_tree.py` writes): 4·2^H PLPs, 7·2^H − 1 control nodes.
    Tree {
        /// The tree's height (the paper used 2..13).
        #[arg(value_name = "H")]
        height: u32,
        /// Where to write plps/, control_graph.xml and configurations.xml.
        #[arg(value_name = "DIR")]
        dir: PathBuf,
    },
    /// One launcher running N PLPs in sequence ("scalability test", what
    /// `multiply_ptas.py` writes): N PLPs, one control node.
    Sequence {
        /// How many PLPs (the paper used 50..90,000).
        #[arg(value_name = "N")]
        length: u32,
        /// Where to write plps/, control_graph.xml and configurations.xml.
        #[arg(value_name = "DIR")]
        dir: PathBuf,
    },
}

/// Runs `plp gen`.
pub fn run(args: &GenArgs) -> Result<ExitCode, Diagnostics> {
    let out = match &args.family {
        Family::Tree { height, dir } => generate::write_tree(*height, dir)?,
        Family::Sequence { length, dir } => generate::write_sequence(*length, dir)?,
    };
    report(&out);
    Ok(ExitCode::SUCCESS)
}

fn report(out: &Generated) {
    let (dir, graph, config) = (
        out.plp_dir.display(),
        out.control_graph.display(),
        out.configurations.display(),
    );
    if out.removed > 0 {
        println!("removed {} PLP copies of an earlier run", out.removed);
    }
    println!(
        "wrote {} PLP documents to {dir}, a control graph of {} nodes to {graph}, and {config}",
        out.plp_files, out.nodes
    );
    println!("compile with:  plp compile {dir} {graph} {config} -o system.xml");
    println!(
        "the original:  java -jar CodeGenerator.jar -verify {dir} {graph} system.xml {config}"
    );
}
