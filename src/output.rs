//! What the command line does when its standard output fails, for every command that prints: a
//! closed pipe (`vbi … | head -1`) ends the process quietly, by SIGPIPE, as other command-line tools
//! end; any other failure (a full disk, `> /dev/full`) gives a message and exit code 1, not a panic.

/// Puts both rules in place; called first thing in `main`.
pub fn install() {
    // SAFETY: resetting a signal's disposition to the default before any thread runs.
    #[cfg(unix)]
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let message = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| info.payload().downcast_ref::<&str>().copied())
            .unwrap_or("");
        // `print!` and `println!` panic with this when standard output cannot be written.
        if let Some(why) = message.strip_prefix("failed printing to stdout: ") {
            eprintln!("error: cannot write to standard output: {why}");
            std::process::exit(1);
        }
        default(info);
    }));
}
