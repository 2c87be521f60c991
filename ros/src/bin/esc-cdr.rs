//! `esc-cdr`: this crate's CDR codec on the command line, one request a line on stdin, for
//! cross-checks against other implementations (the tests compare it with rosbags).
//!
//! `encode <Type> <json>` → the sample's hex; `decode <Type> <hex>` → the message as json;
//! a failure answers `error: <reason>`. Types: Twist TwistStamped Odometry PoseStamped
//! PoseWithCovarianceStamped Float32 Float64 Clock.

use esc_ros::cdr::{
    Clock, Float32, Float64, Message, Odometry, PoseStamped, PoseWithCovarianceStamped, Twist, TwistStamped,
};
use serde::{de::DeserializeOwned, Serialize};
use std::io::{BufRead, Write};

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// Hex digit pairs as bytes; anything else (odd length, a non-hex or non-ASCII character) is an
/// error naming where, never a panic.
fn unhex(text: &str) -> Result<Vec<u8>, String> {
    let digits = text.as_bytes();
    if !digits.len().is_multiple_of(2) {
        return Err(format!("odd hex length {}", digits.len()));
    }
    let digit = |i: usize| {
        char::from(digits[i])
            .to_digit(16)
            .filter(|_| digits[i].is_ascii())
            .ok_or_else(|| format!("byte {i} is not a hex digit"))
    };
    (0..digits.len())
        .step_by(2)
        .map(|i| Ok((digit(i)? * 16 + digit(i + 1)?) as u8))
        .collect()
}

fn codec<M: Message + Serialize + DeserializeOwned>(verb: &str, arg: &str) -> Result<String, String> {
    match verb {
        "encode" => {
            let m: M = serde_json::from_str(arg).map_err(|e| e.to_string())?;
            Ok(hex(&m.to_cdr()))
        }
        "decode" => {
            let m = M::from_cdr(&unhex(arg)?).map_err(|e| e.to_string())?;
            serde_json::to_string(&m).map_err(|e| e.to_string())
        }
        other => Err(format!("unknown verb `{other}` (encode, decode)")),
    }
}

fn answer(line: &str) -> Result<String, String> {
    let mut parts = line.splitn(3, ' ');
    let (verb, ty, arg) = (
        parts.next().unwrap_or(""),
        parts.next().unwrap_or(""),
        parts.next().unwrap_or(""),
    );
    match ty {
        "Twist" => codec::<Twist>(verb, arg),
        "TwistStamped" => codec::<TwistStamped>(verb, arg),
        "Odometry" => codec::<Odometry>(verb, arg),
        "PoseStamped" => codec::<PoseStamped>(verb, arg),
        "PoseWithCovarianceStamped" => codec::<PoseWithCovarianceStamped>(verb, arg),
        "Float32" => codec::<Float32>(verb, arg),
        "Float64" => codec::<Float64>(verb, arg),
        "Clock" => codec::<Clock>(verb, arg),
        other => Err(format!("unknown type `{other}`")),
    }
}

fn main() {
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    for line in std::io::stdin().lock().lines() {
        let Ok(line) = line else { break };
        let reply = answer(line.trim()).unwrap_or_else(|e| format!("error: {e}"));
        if writeln!(out, "{reply}").and_then(|_| out.flush()).is_err() {
            break;
        }
    }
}
