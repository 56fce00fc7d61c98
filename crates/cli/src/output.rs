//! Guards on the files a command writes: never an input of the same run, and never an
//! existing regular file that is not an MCAP recording unless `--force` says so.

use std::io::Read;
use std::path::Path;

use crate::error::{CliError, CliResult};

/// The first bytes of every MCAP file.
const MCAP_MAGIC: &[u8; 8] = b"\x89MCAP0\r\n";

/// Whether `out` may be written as a recording of a run that reads `inputs`.
pub fn check_recording(out: &Path, inputs: &[&Path], force: bool) -> CliResult {
    let Ok(existing) = out.canonicalize() else {
        return Ok(()); // a new file
    };
    for input in inputs {
        if input.canonicalize().is_ok_and(|i| i == existing) {
            return Err(CliError::Usage(format!(
                "refusing to record to `{}`: it is this run's input",
                out.display()
            )));
        }
    }
    // A directory fails when it is opened, with the OS's reason; a device (`/dev/null`)
    // holds nothing to lose.
    if force || !existing.is_file() {
        return Ok(());
    }
    let mut head = [0u8; 8];
    let is_mcap = std::fs::File::open(&existing)
        .and_then(|mut f| f.read_exact(&mut head))
        .is_ok_and(|()| &head == MCAP_MAGIC);
    if is_mcap {
        Ok(())
    } else {
        Err(CliError::Usage(format!(
            "refusing to overwrite `{}`: it exists and is not an MCAP recording (add --force to overwrite it)",
            out.display()
        )))
    }
}
