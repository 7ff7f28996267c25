//! `fmu-replay FMU INPUTS.csv [OUT.csv]`: step an FMI 2.0 or 3.0 Co-Simulation FMU over the inputs of
//! a reference-input file and write every output at every communication point.
//!
//! The input file is the Modelica Reference-FMUs' (and FMPy's) `<model>_in.csv`: a header
//! `time,<input>,...` and one row per communication point, the time of row k being k times
//! the step (the time of row 1). Real inputs are numbers, Boolean and Integer ones integers.
//! The FMU is run the way `cargo xtask ref-results` runs the model to write
//! `<model>_ref.csv`: `fmi2SetupExperiment(0, last time)`, the inputs of row 0 set in
//! Initialization Mode, the outputs recorded at t = 0, then for each row k the inputs set and
//! `fmi2DoStep(k h, h)`, the outputs recorded at (k + 1) h. The output is `time` and every
//! output variable in the modelDescription's order, each number in Rust's shortest
//! round-trip form (`{:e}`), so two runs compare byte for byte.
//!
//! It loads the FMU through `fmi2-import` for the platform it was built for
//! (`binaries/linux64`, `binaries/win64`, `binaries/aarch64-linux`; FMI 3.0: `x86_64-linux`,
//! `x86_64-windows`, `aarch64-linux`): `cargo xtask test` runs
//! it natively, the win64 build under Wine and the aarch64 build under QEMU, and compares
//! each with the committed `<model>_ref.csv` (see xtask/src/platforms.rs).

use fmi2_import::{Causality, Fmu, Slave, VarType};
use std::fmt::Write as _;
use std::path::Path;
use std::process::ExitCode;

/// An input column: value reference and type.
struct Column {
    vr: u32,
    ty: VarType,
}

/// The rows of an input file: times and, per row, one text value per column.
struct Inputs {
    columns: Vec<Column>,
    rows: Vec<(f64, Vec<String>)>,
}

/// Upper bound of the input file's size: the reference inputs are some 100 kB.
const MAX_INPUT_BYTES: u64 = 64 << 20;

fn read_inputs(path: &Path, fmu: &Fmu) -> Result<Inputs, String> {
    let err = |what: String| format!("{}: {what}", path.display());
    let size = std::fs::metadata(path).map_err(|e| err(format!("cannot read it: {e}")))?.len();
    if size > MAX_INPUT_BYTES {
        return Err(err(format!("{size} bytes, more than the {MAX_INPUT_BYTES} this program reads")));
    }
    let text = std::fs::read_to_string(path).map_err(|e| err(format!("cannot read it: {e}")))?;
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header = lines.next().ok_or_else(|| err("it is empty".into()))?;
    let mut names = header.split(',').map(str::trim);
    if names.next() != Some("time") {
        return Err(err("its first column is not `time`".into()));
    }
    let mut columns = Vec::new();
    for name in names {
        let v = fmu.info().find(name).ok_or_else(|| err(format!("column `{}`: {}", fmi2_import::clip::clip(name), fmu.info().hint(name))))?;
        if v.causality != Causality::Input {
            return Err(err(format!("column `{}` is not an input of {}", v.name, fmu.info().model_identifier)));
        }
        columns.push(Column { vr: v.vr, ty: v.ty });
    }
    let mut rows = Vec::new();
    for (i, line) in lines.enumerate() {
        let mut cells = line.split(',').map(|c| c.trim().to_string());
        let t = cells.next().and_then(|c| c.parse::<f64>().ok()).filter(|t| t.is_finite());
        let t = t.ok_or_else(|| err(format!("row {}: its time is not a finite number", i + 2)))?;
        let cells: Vec<String> = cells.collect();
        if cells.len() != columns.len() {
            return Err(err(format!("row {}: {} values for {} inputs", i + 2, cells.len(), columns.len())));
        }
        rows.push((t, cells));
    }
    if rows.len() < 2 || rows[0].0 != 0.0 {
        return Err(err("it needs at least two rows, the first at time 0".into()));
    }
    Ok(Inputs { columns, rows })
}

fn set_row(inst: &mut dyn Slave, columns: &[Column], cells: &[String], row: usize) -> Result<(), String> {
    for (c, cell) in columns.iter().zip(cells) {
        let bad = || format!("row {}: `{}` is not a value of this input's type", row + 2, fmi2_import::clip::clip(cell));
        match c.ty {
            VarType::Real => inst.set_real(&[c.vr], &[cell.parse::<f64>().map_err(|_| bad())?]),
            VarType::Boolean => inst.set_boolean(&[c.vr], &[cell.parse::<i32>().map_err(|_| bad())? != 0]),
            VarType::Integer => inst.set_integer(&[c.vr], &[cell.parse::<i32>().map_err(|_| bad())?]),
            VarType::String => return Err("String inputs are not replayed".into()),
        }
        .map_err(|e| e.to_string())?;
    }
    Ok(())
}

fn record(inst: &mut dyn Slave, outputs: &[(u32, VarType)], t: f64, out: &mut String) -> Result<(), String> {
    let _ = write!(out, "{t:e}");
    for &(vr, ty) in outputs {
        match ty {
            VarType::Real => {
                let mut v = [0.0];
                inst.get_real(&[vr], &mut v).map_err(|e| e.to_string())?;
                let _ = write!(out, ",{:e}", v[0]);
            }
            VarType::Integer => {
                let mut v = [0];
                inst.get_integer(&[vr], &mut v).map_err(|e| e.to_string())?;
                let _ = write!(out, ",{}", v[0]);
            }
            VarType::Boolean => {
                let mut v = [false];
                inst.get_boolean(&[vr], &mut v).map_err(|e| e.to_string())?;
                let _ = write!(out, ",{}", v[0] as i32);
            }
            VarType::String => return Err("String outputs are not recorded".into()),
        }
    }
    out.push('\n');
    Ok(())
}

fn replay(fmu_path: &Path, inputs_path: &Path) -> Result<String, String> {
    let fmu = Fmu::open(fmu_path).map_err(|e| e.to_string())?;
    let inputs = read_inputs(inputs_path, &fmu)?;
    let outputs: Vec<&fmi2_import::VarInfo> = fmu.info().variables.iter().filter(|v| v.causality == Causality::Output).collect();
    let mut text = std::iter::once("time").chain(outputs.iter().map(|v| v.name.as_str())).collect::<Vec<_>>().join(",");
    text.push('\n');
    let outputs: Vec<(u32, VarType)> = outputs.iter().map(|v| (v.vr, v.ty)).collect();
    let step = inputs.rows[1].0;
    if !(step > 0.0) {
        return Err(format!("{}: the second row's time, the step, is not positive", inputs_path.display()));
    }
    let n = inputs.rows.len() - 1;
    let mut inst = fmu.instantiate("replay").map_err(|e| e.to_string())?;
    let fail = |e: fmi2_import::Error| e.to_string();
    inst.setup_experiment(0.0, Some(inputs.rows[n].0)).map_err(fail)?;
    inst.enter_initialization_mode().map_err(fail)?;
    set_row(&mut inst, &inputs.columns, &inputs.rows[0].1, 0)?;
    inst.exit_initialization_mode().map_err(fail)?;
    record(&mut inst, &outputs, 0.0, &mut text)?;
    for k in 0..n {
        let t = k as f64 * step;
        set_row(&mut inst, &inputs.columns, &inputs.rows[k].1, k)?;
        inst.do_step(t, step).map_err(fail)?;
        record(&mut inst, &outputs, (k + 1) as f64 * step, &mut text)?;
    }
    inst.terminate().map_err(fail)?;
    Ok(text)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 2 || args.len() > 3 || args[0].starts_with('-') {
        eprintln!("usage: fmu-replay FMU INPUTS.csv [OUT.csv]   (writes to stdout without OUT.csv)");
        return ExitCode::from(2);
    }
    match replay(Path::new(&args[0]), Path::new(&args[1])) {
        Ok(text) => {
            let written = match args.get(2) {
                Some(out) => std::fs::write(out, text).map_err(|e| format!("cannot write {out}: {e}")),
                None => {
                    use std::io::Write;
                    std::io::stdout().write_all(text.as_bytes()).map_err(|e| format!("cannot write to stdout: {e}"))
                }
            };
            match written {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::FAILURE
                }
            }
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
