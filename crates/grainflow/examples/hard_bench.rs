//! Hard-sphere benchmarks (docs/benchmarks.md §3–4): `cargo run --release -p grainflow --example
//! hard_bench -- NAME [SIDE [COLLISIONS]]`, NAME = hard-gas-1m | hard-shear-110k. SIDE
//! replaces the lattice side (100 and 48) for scaling studies; prints one JSON line.

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let name = args.first().map_or("hard-gas-1m", String::as_str);
    let side = args.get(1).map(|s| s.parse().expect("SIDE is an integer"));
    let collisions = args
        .get(2)
        .map(|s| s.parse().expect("COLLISIONS is an integer"));
    match grainflow::hard::bench::run_benchmark(name, side, collisions) {
        Ok(r) => println!(
            "{}",
            serde_json::to_string(&serde_json::json!({ "benchmark": name, "report": r }))
                .expect("serialisable")
        ),
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    }
}
