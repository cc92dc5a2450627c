//! Compiles the SSL `.proto` files in `proto/` with protox (pure Rust, no system protoc) and
//! prost-build.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let files = [
        "messages_robocup_ssl_wrapper.proto",
        "ssl_gc_referee_message.proto",
        "ssl_simulation_robot_control.proto",
        "ssl_simulation_robot_feedback.proto",
        "ssl_simulation_control.proto",
        "ssl_simulation_synchronous.proto",
        "grSim_Packet.proto",
        "grSim_Robotstatus.proto",
    ];
    println!("cargo:rerun-if-changed=proto");
    let fds = protox::compile(files, ["proto"])?;
    prost_build::Config::new().compile_fds(fds)?;
    Ok(())
}
