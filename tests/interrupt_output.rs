//! After a stop request ([`flexrobot::interrupt::request`]) an output file is abandoned: the write fails
//! naming the path, the target keeps its old content and no temporary file is left. One test in its own
//! process: the stop flag is process-wide and never cleared.

use flexrobot::interrupt::{self, Signal};
use flexrobot::output::write_atomically;

#[test]
fn a_write_after_a_stop_request_is_abandoned() {
    let dir =
        std::env::temp_dir().join(format!("flexrobot-interrupt-output-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("run.csv");
    std::fs::write(&path, "old").unwrap();
    assert_eq!(interrupt::requested(), None);
    // The stop arrives in the middle of the content.
    let e = write_atomically(&path, |w| {
        w.write_all(b"t,x\n")?;
        interrupt::request(Signal::Terminate);
        w.write_all(&[b'0'; 1 << 16])
    })
    .unwrap_err();
    assert!(e.to_string().contains("run.csv"), "{e}");
    assert!(e.to_string().contains("interrupted by SIGTERM"), "{e}");
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "old");
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
    // The first request wins, and a later write fails at once.
    interrupt::request(Signal::Interrupt);
    assert_eq!(interrupt::requested(), Some(Signal::Terminate));
    assert_eq!(Signal::Terminate.exit_code(), 143);
    assert_eq!(Signal::Interrupt.exit_code(), 130);
    assert!(write_atomically(&dir.join("new.csv"), |w| w.write_all(b"x")).is_err());
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
    std::fs::remove_dir_all(&dir).unwrap();
}
