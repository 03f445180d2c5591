//! The CLI's error: one line of text and an exit code.

use std::fmt;
use std::path::Path;

/// A failure the CLI reports as one line on stderr.
#[derive(Debug)]
pub struct CliError {
    message: String,
    code: u8,
}

impl CliError {
    /// Bad input or usage (exit code 2), with a message that names the file and the problem.
    pub fn input(message: impl Into<String>) -> Self {
        CliError {
            message: message.into(),
            code: 2,
        }
    }

    /// Bad input in `file`: the message is prefixed with the file's path.
    pub fn in_file(file: &Path, problem: impl fmt::Display) -> Self {
        CliError::input(format!("{}: {problem}", file.display()))
    }

    /// A failure of the machine rather than the input (exit code 2 too, but worded as such).
    pub fn io(file: &Path, err: &std::io::Error) -> Self {
        CliError::input(format!("{}: {err}", file.display()))
    }

    /// The process exit code for this error.
    pub fn exit_code(&self) -> u8 {
        self.code
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // Keep it one line whatever the underlying error printed.
        let one_line = self.message.replace('\n', " ");
        f.write_str(&one_line)
    }
}

impl std::error::Error for CliError {}
