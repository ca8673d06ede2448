//! `profile-loop native|c_abi [steps]`: runs the Case 1 closed loop (default 2 000 steps of
//! 1 ms) natively or through the C ABI of the packaged FMUs, for a profiler, e.g.
//! `valgrind --tool=callgrind target/release/profile-loop native 2000`.

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mode = args.get(1).map(String::as_str).unwrap_or("native");
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(2000);
    let m = match mode {
        "native" => fmu_host::native::ClosedLoop::new().run(n, fmu_host::wiring::H),
        "c_abi" => {
            let (plant, controller) =
                fmu_host::closed_loop::Side::pair_in(&fmu_host::paths::fmu_dir()).unwrap_or_else(|e| panic!("{e}"));
            fmu_host::closed_loop::ClosedLoop::case1(&plant, &controller, n as f64 * fmu_host::wiring::H)
                .run(n, fmu_host::wiring::H)
        }
        other => {
            eprintln!("usage: profile-loop native|c_abi [steps] (got {other:?})");
            std::process::exit(2);
        }
    };
    println!("{mode}: {n} steps, q = {:?}", &m[..4]);
}
