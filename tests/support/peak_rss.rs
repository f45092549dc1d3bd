//! `peak-rss COMMAND [ARGS]...`: runs COMMAND to its end (its stdout discarded, its stderr
//! this tool's own) and prints its peak resident memory and exit status on stdout, as
//! `KIB STATUS` (`ru_maxrss` from `wait4`, KiB on Linux; STATUS −1 if a signal ended it).
//!
//! Why a process of its own: Linux carries a process's peak RSS across `exec` from the
//! address space it had before (exec records the old one's high-water mark), and a child
//! that a test spawns shares or copies the test process's memory until it execs. So a
//! `wait4` in the test reports at least the test process's own peak, which grows with the
//! other tests running beside it (seen: 22 MiB at 1 h, 28 MiB at 3 h for a tolerance run
//! whose own peak is 11-12 MiB). Spawned from this small process, the command's peak is its
//! own, with this process's high-water mark (about 2 MiB) as a floor.

#[cfg(unix)]
// The child is reaped by `wait4` below, which gives its rusage (`Child::wait` would not).
#[allow(clippy::zombie_processes)]
fn main() {
    use std::process::{exit, Command, Stdio};
    let mut args = std::env::args_os().skip(1);
    let Some(program) = args.next() else {
        eprintln!("usage: peak-rss COMMAND [ARGS]...");
        exit(2)
    };
    let child = match Command::new(&program)
        .args(args)
        .stdout(Stdio::null())
        .spawn()
    {
        Ok(child) => child,
        Err(e) => {
            eprintln!("peak-rss: {}: {e}", program.to_string_lossy());
            exit(2)
        }
    };
    let pid = child.id() as libc::pid_t;
    let mut status = 0;
    // SAFETY: `rusage` is plain data (zero is a valid value), and wait4 writes it and the
    // status for the child spawned above, which nothing else waits for.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let reaped = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
    if reaped != pid {
        eprintln!("peak-rss: wait4: {}", std::io::Error::last_os_error());
        exit(2)
    }
    let code = if libc::WIFEXITED(status) {
        libc::WEXITSTATUS(status)
    } else {
        -1
    };
    println!("{} {code}", usage.ru_maxrss);
}

#[cfg(not(unix))]
fn main() {
    eprintln!("peak-rss: needs a Unix wait4");
    std::process::exit(2)
}
