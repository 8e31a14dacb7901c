mod cli;

fn main() -> std::process::ExitCode {
    // MPI, when built with it, lives as long as the program.
    let session = match nadare::ranks::init() {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return std::process::ExitCode::FAILURE;
        }
    };
    match cli::main() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            let ranks = nadare::ranks::world();
            let who = if ranks.is_root() {
                String::new()
            } else {
                format!("rank {}: ", ranks.rank())
            };
            // One write: a rank's abort kills the others, and must not cut
            // their line short (stderr writes each formatted piece apart).
            let line = format!("{who}error: {e:#}\n");
            let _ = std::io::Write::write_all(&mut std::io::stderr(), line.as_bytes());
            if e.downcast_ref::<cli::OnEveryRank>().is_none() {
                session.abort_if_shared();
            }
            std::process::ExitCode::FAILURE
        }
    }
}
