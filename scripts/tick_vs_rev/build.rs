//! Writes the `robot!` invocations for the robots of the work tree (the ROBOTS variable that
//! scripts/bench_tick_vs_rev.sh sets).
fn main() {
    let robots = std::env::var("ROBOTS").expect("ROBOTS: the robots, space separated");
    let calls: String = robots
        .split_whitespace()
        .map(|r| format!("robot!(\"{r}\", old_{r}, new_{r});\n"))
        .collect();
    let out = std::path::Path::new(&std::env::var("OUT_DIR").unwrap()).join("robots.rs");
    std::fs::write(out, format!("{{\n{calls}}}\n")).unwrap();
    println!("cargo:rerun-if-env-changed=ROBOTS");
}
