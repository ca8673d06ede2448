//! The valgrind workload (`closed_loop_c_abi`, run by `scripts/valgrind.sh`) in a short
//! version, so that it keeps working: it exits 0 and reports every part, FMI 2.0 and FMI 3.0.

use std::process::Command;

#[test]
fn closed_loop_c_abi_runs_every_part() {
    let out = Command::new(env!("CARGO_BIN_EXE_closed_loop_c_abi"))
        .args(["--seconds", "0.2", "--step", "0.001", "--cycles", "12", "--cycles3", "12", "--state-cycles", "12"])
        .output()
        .expect("run closed_loop_c_abi");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "exit {:?}\n{stdout}\n{stderr}", out.status);
    assert!(stdout.contains("closed loop Case 1: 200 steps"), "{stdout}");
    for id in ["AuvCmgPlant", "FtcesoSmcController"] {
        assert!(stdout.contains(&format!("{id}: 12 instantiate/free cycles")), "{stdout}");
        assert!(stdout.contains(&format!("{id}: 12 FMU state get/serialize/deserialize/set/free cycles")), "{stdout}");
        assert!(stdout.contains(&format!("{id}: 12 FMI 3 Co-Simulation instantiate/free cycles")), "{stdout}");
        assert!(
            stdout.contains(&format!("{id}: 12 FMI 3 FMU state get/serialize/deserialize/set/free cycles")),
            "{stdout}"
        );
    }
    assert!(stdout.contains("AuvCmgPlant: 12 FMI 3 Model Exchange instantiate/free cycles"), "{stdout}");
    assert!(
        stdout
            .contains("closed loop Case 1 through FMI 3.0 (arrays): 200 steps, bit-identical to FMI 2.0 at every step"),
        "{stdout}"
    );
}

#[test]
fn closed_loop_c_abi_refuses_bad_arguments() {
    let out = Command::new(env!("CARGO_BIN_EXE_closed_loop_c_abi")).args(["--nope", "1"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
}
