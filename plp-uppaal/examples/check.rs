//! Checks UPPAAL files structurally and prints the findings:
//! `cargo run -p plp-uppaal --example check -- [--smc=always|never|auto] FILE…`.

use plp_uppaal::{CheckOptions, SmcRules, check_file};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut smc = SmcRules::Always;
    let mut failed = false;
    for arg in std::env::args().skip(1) {
        match arg.as_str() {
            "--smc=always" => smc = SmcRules::Always,
            "--smc=never" => smc = SmcRules::Never,
            "--smc=auto" => smc = SmcRules::Auto,
            path => {
                let d = check_file(path, &CheckOptions { smc, file: None })?;
                if d.is_empty() {
                    println!("{path}: ok");
                } else {
                    failed |= d.has_errors();
                    println!("{d}");
                }
            }
        }
    }
    if failed {
        std::process::exit(1);
    }
    Ok(())
}
