//! Real-time scheduling for the wall-clock control loop (SCHED_FIFO), as ROS 2 real-time
//! executors do: the loop's wake-ups then preempt zenoh's and everyone else's threads.

/// Puts the calling thread under SCHED_FIFO at `priority` (1..=99). Needs CAP_SYS_NICE or an
/// `rtprio` limit; the error says why it was refused.
pub fn raise(priority: u8) -> Result<(), String> {
    let param = libc::sched_param {
        sched_priority: i32::from(priority.clamp(1, 99)),
    };
    // SAFETY: `param` is a valid sched_param for the call's duration; pid 0 is this thread.
    let rc = unsafe { libc::sched_setscheduler(0, libc::SCHED_FIFO, &param) };
    if rc == 0 {
        Ok(())
    } else {
        Err(format!(
            "SCHED_FIFO {priority} refused: {}; grant CAP_SYS_NICE or an rtprio limit, or set realtime_priority = 0",
            std::io::Error::last_os_error()
        ))
    }
}
