//! The binaries as a user runs them: `esc-node --check` prints the keys of both flavours (a
//! contract: robots and bridges are configured with them), and a wrong input ends either
//! binary with status 2 and a line naming the field and the value.

use std::process::{Command, Output};

fn run(binary: &str, args: &[&str]) -> Output {
    Command::new(binary)
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("{binary}: {e}"))
}

fn stdout(output: &Output) -> String {
    assert!(output.status.success(), "{output:?}");
    String::from_utf8_lossy(&output.stdout).into_owned()
}

#[test]
fn check_prints_the_keys_of_both_flavours() {
    let node = env!("CARGO_BIN_EXE_esc-node");
    let bridge = stdout(&run(node, &["--check", "--namespace", "tb3_0"]));
    let lines: Vec<&str> = bridge.lines().map(str::trim_end).collect();
    assert_eq!(
        lines,
        [
            "cmd_vel    tb3_0/cmd_vel",
            "pose       tb3_0/odom",
            "measurement known (J from the pose)",
            "telemetry  tb3_0/esc/telemetry",
            "enable     tb3_0/esc/enable",
            "params     tb3_0/esc/params",
            "alive      tb3_0/esc/alive",
        ]
    );
    let rmw = stdout(&run(node, &["--check", "--flavour", "rmw_zenoh"]));
    assert!(
        rmw.starts_with(
            "cmd_vel    0/cmd_vel/geometry_msgs::msg::dds_::Twist_/\
             RIHS01_9c45bf16fe0983d80e3cfe750d6835843d265a9a6c46bd2e609fcddde6fb8d2a\n"
        ),
        "{rmw}"
    );
}

#[test]
fn a_wrong_flavour_exits_2_naming_it() {
    for binary in [
        env!("CARGO_BIN_EXE_esc-node"),
        env!("CARGO_BIN_EXE_esc-robot-sim"),
    ] {
        let output = run(binary, &["--flavour", "dds"]);
        assert_eq!(output.status.code(), Some(2), "{binary}: {output:?}");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(stderr.contains("`flavour` = dds"), "{binary}: {stderr}");
    }
}
