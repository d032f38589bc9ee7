//! Starting child processes that die with this process, from whichever
//! thread asks.
//!
//! `PR_SET_PDEATHSIG` sends its signal when the child's parent *thread*
//! exits, not its process: a child spawned from a short-lived thread would be
//! killed as soon as that thread ended. Children are therefore spawned by one
//! thread that lives as long as the process, so the signal comes only when
//! the process itself dies (a SIGKILLed campaign included).

use std::process::{Child, Command};
use std::sync::mpsc::{channel, Sender};
use std::sync::Mutex;

type Request = (Command, Sender<std::io::Result<Child>>);

/// The spawner thread's queue, the thread started by the first request.
static SPAWNER: Mutex<Option<Sender<Request>>> = Mutex::new(None);

fn spawner() -> std::io::Result<Sender<Request>> {
    let mut queue = SPAWNER.lock().map_err(|_| std::io::Error::other("the spawner's lock is poisoned"))?;
    if let Some(tx) = queue.as_ref() {
        return Ok(tx.clone());
    }
    let (tx, rx) = channel::<Request>();
    std::thread::Builder::new().name("focusnbv-spawner".into()).spawn(move || {
        // never returns while the process lives: a sender stays in the static
        for (mut cmd, reply) in rx {
            let _ = reply.send(cmd.spawn());
        }
    })?;
    *queue = Some(tx.clone());
    Ok(tx)
}

/// Spawns `cmd` so that it is killed (SIGKILL) when this process dies, and
/// only then: also when the calling thread ends first.
pub fn spawn_dying_with_process(mut cmd: Command) -> std::io::Result<Child> {
    use std::os::unix::process::CommandExt;
    let parent = std::process::id();
    // SAFETY: prctl(2), getppid(2) and raise(3) are async-signal-safe and
    // touch no memory of the parent: all a pre-exec hook may do.
    unsafe {
        cmd.pre_exec(move || {
            // had the process died before this line, the parent is already another
            if libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            if libc::getppid() as u32 != parent {
                libc::raise(libc::SIGKILL);
            }
            Ok(())
        });
    }
    let (tx, rx) = channel();
    spawner()?.send((cmd, tx)).map_err(|_| std::io::Error::other("the spawner thread is gone"))?;
    rx.recv().map_err(|_| std::io::Error::other("the spawner thread is gone"))?
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lives(pid: u32) -> bool {
        std::fs::read_to_string(format!("/proc/{pid}/stat"))
            .is_ok_and(|s| s.rsplit_once(')').is_some_and(|(_, rest)| !rest.trim_start().starts_with('Z')))
    }

    #[test]
    fn a_child_outlives_the_thread_that_spawned_it() {
        let mut child = std::thread::spawn(|| {
            let mut c = Command::new("sleep");
            c.arg("30");
            spawn_dying_with_process(c).unwrap()
        })
        .join()
        .unwrap();
        // the spawning thread has ended; PR_SET_PDEATHSIG tied to it would have killed the child
        std::thread::sleep(std::time::Duration::from_millis(300));
        let alive = lives(child.id());
        child.kill().unwrap();
        child.wait().unwrap();
        assert!(alive, "the child died with the thread that spawned it");
    }
}
