//! Issue 23's fuzz test: 120 copies of fes_bike.fmu, each with its library's ELF header or
//! program headers corrupted (bit flips and random bytes, seeded), each opened and
//! instantiated through the master's importer. This process must survive every one; each case
//! either runs or is an error naming its FMU; no temporary folder is left behind.

mod common;

use common::*;
use fmi2_import::Fmu;

const CASES: usize = 120;

/// Corrupt one to three bytes of `b`'s ELF header (the first 64 bytes) or program header
/// table: a flipped bit, or a random byte.
fn corrupt(b: &mut [u8], rng: &mut Rng) {
    let phoff = u64::from_le_bytes(b[32..40].try_into().unwrap()) as usize;
    let phentsize = u16::from_le_bytes(b[54..56].try_into().unwrap()) as usize;
    let phnum = u16::from_le_bytes(b[56..58].try_into().unwrap()) as usize;
    let table = phoff..phoff + phentsize * phnum;
    for _ in 0..1 + rng.below(3) {
        let at = if rng.below(4) == 0 { rng.below(64) as usize } else { table.start + rng.below(table.len() as u64) as usize };
        if rng.below(3) == 0 {
            b[at] = rng.below(256) as u8;
        } else {
            b[at] ^= 1 << rng.below(8);
        }
    }
}

#[test]
fn a_hundred_and_twenty_corrupted_libraries_leave_the_master_running() {
    use_this_worker();
    std::env::set_var("FESCYCLE_PROBE_TIMEOUT", "5");
    let cases = tempfile::tempdir().unwrap();
    // This process's temporary folders go here, to be counted.
    let tmp = tempfile::tempdir().unwrap();
    std::env::set_var("TMPDIR", tmp.path());

    let bike = fmu("fes_bike.fmu");
    let mut rng = Rng(0x2023_0023_dead_beef);
    let (mut ran, mut crashed, mut hung, mut refused) = (0, 0, 0, 0);
    let mut signals = std::collections::BTreeMap::<String, usize>::new();
    for k in 0..CASES {
        let evil = cases.path().join(format!("evil-{k}.fmu"));
        patched(&bike, &evil, |b| corrupt(b, &mut rng));
        let result = Fmu::open(&evil).and_then(|f| f.instantiate("bike").map(drop));
        match result {
            Ok(()) => ran += 1,
            Err(e) => {
                let msg = e.to_string();
                assert!(msg.contains(&format!("evil-{k}.fmu")), "case {k}: the error does not name the FMU: {msg}");
                if msg.contains("did not finish loading") {
                    hung += 1;
                } else if msg.contains("when probed in a child process") {
                    crashed += 1;
                    let signal = msg.split("crashed (").nth(1).and_then(|r| r.split(')').next()).unwrap_or("no signal");
                    *signals.entry(signal.to_string()).or_insert(0) += 1;
                } else {
                    refused += 1;
                }
            }
        }
        assert_eq!(fmu_folders(tmp.path()), Vec::<String>::new(), "case {k} left a temporary folder");
    }
    eprintln!("{CASES} corrupted libraries: {ran} ran, {crashed} crashed when probed, {hung} hung when probed, {refused} refused by the loader; signals {signals:?}");
    assert!(crashed > 0, "the corruptions should include crashing ones");
}
