//! The stepping loop allocates nothing: a counting global allocator sees no allocation
//! between the 10th sample and the end of a run through the FMUs (the FMUs' own shared
//! libraries have their own allocator, so this counts the master alone), with the CSV writer
//! and the metrics observing every sample.

#![allow(clippy::result_large_err)]
mod common;
use fescycle::TomlFile;
use common::*;
use fescycle::metrics::{Metrics, Roles};
use fescycle::observe::{Column, Observer};
use fescycle::system::{RunControl, System};
use std::alloc::{GlobalAlloc, Layout, System as SysAlloc};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

struct Counting;
static ALLOCS: AtomicU64 = AtomicU64::new(0);
static COUNTING: AtomicBool = AtomicBool::new(false);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        if COUNTING.load(Ordering::Relaxed) {
            ALLOCS.fetch_add(1, Ordering::Relaxed);
        }
        SysAlloc.alloc(l)
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        SysAlloc.dealloc(p, l)
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        if COUNTING.load(Ordering::Relaxed) {
            ALLOCS.fetch_add(1, Ordering::Relaxed);
        }
        SysAlloc.realloc(p, l, n)
    }
}

#[global_allocator]
static A: Counting = Counting;

/// Starts counting at sample 10, stops at the last one.
struct Probe {
    k: u64,
    last: u64,
    at_end: u64,
}

impl Observer for Probe {
    fn start(&mut self, _: &[Column]) -> fescycle::Result<()> {
        Ok(())
    }
    fn sample(&mut self, _t: f64, _v: &[f64]) -> fescycle::Result<()> {
        if self.k == 10 {
            ALLOCS.store(0, Ordering::SeqCst);
            COUNTING.store(true, Ordering::SeqCst);
        }
        if self.k == self.last {
            COUNTING.store(false, Ordering::SeqCst);
            self.at_end = ALLOCS.load(Ordering::SeqCst);
        }
        self.k += 1;
        Ok(())
    }
}

#[test]
fn stepping_allocates_nothing() {
    // The counter counts.
    COUNTING.store(true, Ordering::SeqCst);
    let b = std::hint::black_box(Box::new(7u64));
    COUNTING.store(false, Ordering::SeqCst);
    assert!(ALLOCS.load(Ordering::SeqCst) >= 1 && *b == 7);
    let mut s = fescycle::scenario::Scenario::from_file(&example_path()).unwrap();
    s.set_stop_time(3.0).unwrap();
    let mut sys = System::build(&s, &fescycle::BuildOptions { metrics: true, ..opts(false) }).unwrap();
    let mut csv_dir = tempfile::tempdir().unwrap();
    let mut csv = fescycle::results::CsvWriter::create(&csv_dir.path().join("r.csv"), 100).unwrap();
    let roles = Roles::from_columns(sys.columns(), &sys.models());
    let mut metrics = Metrics::new(roles, 1.0);
    let mut p = Probe { k: 0, last: s.steps, at_end: u64::MAX };
    sys.run(&mut [&mut csv, &mut metrics, &mut p], RunControl::default()).unwrap();
    assert_eq!(p.at_end, 0, "allocations while stepping (with the CSV writer streaming and the metrics summing)");
    // The metrics did sum: every family's signals are recorded.
    let m = metrics.results();
    for k in ["mean_cadence_rpm", "thesis_mean_pulse_width_us", "clutch_engagement_frequency_hz", "thesis_efficiency_percent", "final"] {
        assert!(m.contains_key(k), "no {k} in {m:?}");
    }
    let _ = &mut csv_dir;
}
