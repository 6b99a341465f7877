//! Per-phase timings of the export pipeline on a benchmark system:
//! `cargo run --release --example phases -- tree 13` (or `sequence 90000`).

use std::io;
use std::time::Instant;

/// Wall time and this thread's on-CPU time (Linux), since `start`: the
/// machine may be shared, and CPU time is steadier than wall time.
struct Clock {
    wall: Instant,
    cpu: f64,
}

fn cpu_seconds() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(0.0, |ns| ns / 1e9)
}

fn status_mb(field: &str) -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            let line = s.lines().find(|l| l.starts_with(field))?;
            line.split_whitespace().nth(1)?.parse::<u64>().ok()
        })
        .map_or(0, |kb| kb / 1024)
}

impl Clock {
    fn start() -> Clock {
        Clock {
            wall: Instant::now(),
            cpu: cpu_seconds(),
        }
    }
    fn show(&self) -> String {
        format!(
            "{:>7.3} s wall {:>7.3} s cpu  (rss {:>5} MB, peak {:>5} MB)",
            self.wall.elapsed().as_secs_f64(),
            cpu_seconds() - self.cpu,
            status_mb("VmRSS:"),
            status_mb("VmHWM:")
        )
    }
}

use plp::reference::benchmarks;
use plp::translate::translate;
use plp::uppaal::{WriteOptions, write_network};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    sizes();
    let args: Vec<String> = std::env::args().collect();
    let family = args.get(1).map_or("tree", String::as_str);
    let size: u32 = args.get(2).map_or(Ok(13), |s| s.parse())?;
    let t = Clock::start();
    let system = match family {
        "tree" => benchmarks::tree(size),
        _ => benchmarks::sequence(size),
    }
    .map_err(|d| d.to_string())?;
    println!("build system     {}", t.show());
    let t = Clock::start();
    let found = plp::validate::validate(&system);
    println!(
        "validate         {} ({} diagnostics)",
        t.show(),
        found.len()
    );
    let t = Clock::start();
    let translation = translate(&system).map_err(|d| d.to_string())?;
    println!("translate        {}", t.show());
    let net = &translation.network;
    let t = Clock::start();
    let problems = net.validate();
    println!(
        "  (ir validate   {}, {} problems)",
        t.show(),
        problems.len()
    );
    println!("  {}", net.stats());
    let t = Clock::start();
    drop(system);
    println!("drop system      {}", t.show());
    for (name, options) in [
        ("write default", WriteOptions::default()),
        ("write compact", WriteOptions::compact()),
    ] {
        let t = Clock::start();
        write_network(net, &[], &options, io::sink())?;
        println!("{name}    {}", t.show());
    }
    let t = Clock::start();
    drop(translation);
    println!("drop network     {}", t.show());
    Ok(())
}

#[allow(dead_code)]
fn sizes() {
    use plp::ir::*;
    use std::mem::size_of;
    println!(
        "sizes: Location {} Edge {} Automaton {} Expr {} Update {} Sync {} LocationOrigin {} Branchpoint {}",
        size_of::<Location>(),
        size_of::<Edge>(),
        size_of::<Automaton>(),
        size_of::<Expr>(),
        size_of::<Update>(),
        size_of::<Sync>(),
        size_of::<LocationOrigin>(),
        size_of::<Branchpoint>()
    );
}
