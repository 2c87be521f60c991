//! zenoh-bridge-ros2dds for the tests: a zenoh runtime with the ROS 2 DDS plugin declared
//! statically, as the bridge's own binary does, configured from one JSON5 file.
//!
//! Usage: `esc-test-ros2dds-bridge CONFIG.json5`. The file is a zenoh configuration with a
//! `plugins.ros2dds` section (domain, namespace, allow lists); `ROS_DISTRO` in the environment
//! picks the GID size (humble: 24 bytes). Runs until SIGTERM or SIGINT.

use zenoh::config::Config;
use zenoh::internal::plugins::PluginsManager;
use zenoh::internal::runtime::RuntimeBuilder;
use zenoh_plugin_trait::Plugin;

#[tokio::main]
async fn main() {
    zenoh::init_log_from_env_or("z=info");
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("usage: esc-test-ros2dds-bridge CONFIG.json5");
        std::process::exit(2);
    };
    let config = match load(&path) {
        Ok(config) => config,
        Err(error) => {
            eprintln!("{path}: {error}");
            std::process::exit(2);
        }
    };
    let mut plugins = PluginsManager::static_plugins_only();
    plugins.declare_static_plugin::<zenoh_plugin_ros2dds::ROS2Plugin, &str>("ros2dds", true);
    let mut runtime = match RuntimeBuilder::new(config).plugins_manager(plugins).build().await {
        Ok(runtime) => runtime,
        Err(error) => {
            eprintln!("zenoh runtime: {error}");
            std::process::exit(1);
        }
    };
    if let Err(error) = runtime.start().await {
        eprintln!("zenoh runtime start: {error}");
        std::process::exit(1);
    }
    announce_running();
    wait_for_signal().await;
}

/// The bridge's own settings on top of the file: timestamps (its publication caches need
/// them), the admin space and plugin loading.
fn load(path: &str) -> Result<Config, String> {
    let mut config = Config::from_file(path).map_err(|e| e.to_string())?;
    for (key, value) in [
        ("timestamping/enabled", "true"),
        ("adminspace/enabled", "true"),
        ("plugins_loading/enabled", "true"),
    ] {
        config
            .insert_json5(key, value)
            .map_err(|e| format!("{key}: {e}"))?;
    }
    Ok(config)
}

fn announce_running() {
    println!(
        "esc-test-ros2dds-bridge: zenoh-plugin-ros2dds {} running",
        zenoh_plugin_ros2dds::ROS2Plugin::PLUGIN_VERSION
    );
}

async fn wait_for_signal() {
    use tokio::signal::unix::{signal, SignalKind};
    let mut term = signal(SignalKind::terminate()).expect("SIGTERM handler");
    tokio::select! {
        _ = term.recv() => {}
        _ = tokio::signal::ctrl_c() => {}
    }
}
