//! Measures the writer on big hand-built networks: time and file size with
//! and without layout, comments and shared templates. Run under
//! `/usr/bin/time -v` for the peak memory:
//!
//! ```text
//! cargo build --release -p plp-uppaal --example measure
//! /usr/bin/time -v target/release/examples/measure build 90000   # network only
//! /usr/bin/time -v target/release/examples/measure sink 90000    # network + write to io::sink()
//! target/release/examples/measure sizes 90000                    # table of sizes and times
//! ```

#[path = "../tests/common/mod.rs"]
mod common;

use std::io::{self, Write};
use std::time::Instant;

use plp_uppaal::{WriteOptions, write_network};

#[derive(Default)]
struct Counter(u64);

impl Write for Counter {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.0 += buf.len() as u64;
        Ok(buf.len())
    }
    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let mode = args.get(1).map_or("sizes", String::as_str);
    let n: usize = args.get(2).map_or(Ok(90_000), |s| s.parse())?;
    let variants: u64 = args.get(3).map_or(Ok(1), |s| s.parse())?;
    let t0 = Instant::now();
    let net = common::big_network(n, variants);
    eprintln!("built {} in {:.2?}", net.stats(), t0.elapsed());
    match mode {
        "build" => {}
        "sink" => {
            let t = Instant::now();
            write_network(&net, &[], &WriteOptions::default(), io::sink())?;
            eprintln!(
                "wrote (default options) to io::sink() in {:.2?}",
                t.elapsed()
            );
        }
        "file" => {
            let path = args
                .get(4)
                .map_or("/tmp/plp-uppaal-measure.xml", String::as_str);
            let t = Instant::now();
            let opts = WriteOptions {
                share_templates: false,
                ..WriteOptions::default()
            };
            plp_uppaal::write_file(path, &net, &[], &opts)?;
            eprintln!("wrote {path} (unshared) in {:.2?}", t.elapsed());
        }
        _ => {
            println!("| layout | comments | share | indent | bytes | time |");
            println!("|---|---|---|---|---:|---:|");
            for share in [true, false] {
                for (layout, comments, indent) in [
                    (true, true, true),
                    (false, true, true),
                    (true, false, true),
                    (false, false, true),
                    (false, false, false),
                ] {
                    let opts = WriteOptions {
                        layout,
                        comments,
                        share_templates: share,
                        indent,
                    };
                    let mut c = Counter::default();
                    let t = Instant::now();
                    write_network(&net, &[], &opts, &mut c)?;
                    println!(
                        "| {layout} | {comments} | {share} | {indent} | {} | {:.2?} |",
                        c.0,
                        t.elapsed()
                    );
                }
            }
        }
    }
    Ok(())
}
