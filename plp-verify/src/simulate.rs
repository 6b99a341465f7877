//! Trajectories of `simulate` queries as CSV.
//!
//! One row per recorded point, in long form: `run,expr,time,value`, with the
//! expression quoted as CSV requires. Points are recorded at the start of a
//! run, whenever an expression's value changes, and at the end.
//!
//! ```
//! use plp_verify::simulate::write_csv;
//! use plp_verify::Trajectory;
//! let t = vec![Trajectory { run: 0, series: vec![vec![(0.0, 1.0), (2.5, 2.0)]], satisfied: true }];
//! let mut out = Vec::new();
//! write_csv(&mut out, &["n, plus".to_string()], &t).unwrap();
//! assert_eq!(String::from_utf8(out).unwrap(), "run,expr,time,value\n0,\"n, plus\",0,1\n0,\"n, plus\",2.5,2\n");
//! ```

use std::io::{self, Write};

use crate::report::{CheckResult, Details, Trajectory};

fn quote(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_owned()
    }
}

/// Writes trajectories as CSV (`run,expr,time,value`).
pub fn write_csv<W: Write>(
    out: &mut W,
    exprs: &[String],
    trajectories: &[Trajectory],
) -> io::Result<()> {
    writeln!(out, "run,expr,time,value")?;
    for t in trajectories {
        for (i, series) in t.series.iter().enumerate() {
            let name = exprs.get(i).map_or_else(|| format!("e{i}"), |e| quote(e));
            for (time, value) in series {
                writeln!(out, "{},{},{},{}", t.run, name, time, value)?;
            }
        }
    }
    Ok(())
}

/// Writes the trajectories of a `simulate` result as CSV; other results
/// write only the header.
pub fn result_csv<W: Write>(out: &mut W, r: &CheckResult) -> io::Result<()> {
    match &r.details {
        Details::Simulate {
            exprs,
            trajectories,
        } => write_csv(out, exprs, trajectories),
        _ => write_csv(out, &[], &[]),
    }
}
