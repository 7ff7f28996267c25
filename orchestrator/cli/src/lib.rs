//! The `fescycle` command line on top of the core (`fescycle`) and the experiments
//! (`fescycle-experiments`): argument parsing ([`commands`]), progress bars ([`progress`]),
//! Ctrl-C ([`signals`]), the figures ([`figures`]), the benchmark's other processes and table
//! ([`bench`]) and the README's generated sections ([`readme`]).

// Errors carry file, line, key and log lines; they are cold paths, so their size is fine.
#![allow(clippy::result_large_err)]
// The doc comments are clap help texts, where <out> means a placeholder, not HTML.
#![allow(rustdoc::invalid_html_tags)]

pub mod bench;
pub mod commands;
pub mod figures;
pub mod progress;
pub mod readme;
pub mod signals;
