//! The FMI 3.0 modelDescription.xml of a [`Model`], drafted from the same variable table the
//! FMI 2.0 one is checked against (`fmi2_export::md::check_model_description`), so the two
//! archives of a model declare the same variables with the same value references, names,
//! units, ranges, start values and dependencies.
//!
//! What FMI 3.0 writes differently: `instantiationToken` for `guid`; one element per variable
//! named by its type (`Float64`, `Int32`, `Boolean`, `String`, `Enumeration`) with the
//! attributes on it; `time`, the independent variable FMI 3.0 requires, at
//! [`crate::time_vr`]; `<Float64Type>`/`<EnumerationType>` type definitions;
//! `<Output>`/`<InitialUnknown>` by value reference (dependencies too); the `fescycle`
//! tool's items of mode parameters in `<Annotations><Annotation type="fescycle">`; the
//! capability flags of FMI 3.0 Co-Simulation.

use crate::ffi::{fmi3_text, time_vr};
use fmi2_export::instance::LOG_CATEGORIES;
use fmi2_export::md::{
    initial_dependencies, is_initial_unknown, mode_variables, start_text, type_attributes, write_items, write_modes_element,
    write_unit_definitions, xml_escape, TOOL,
};
use fmi2_export::variables::{Causality, VarType, Variable};
use fmi2_export::Model;
use std::collections::BTreeSet;
use std::fmt::Write as _;

/// The FMI 3.0 element name of a variable's type.
pub fn element(v: &Variable) -> &'static str {
    if v.enumeration {
        return "Enumeration";
    }
    match v.ty {
        VarType::Real => "Float64",
        VarType::Integer => "Int32",
        VarType::Boolean => "Boolean",
        VarType::String => "String",
    }
}

/// The modelDescription.xml of `M` as an FMI 3.0 Co-Simulation FMU.
pub fn draft<M: Model>() -> String {
    let vars = M::VARIABLES;
    let mut s = String::new();
    let _ = writeln!(s, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        s,
        r#"<fmiModelDescription fmiVersion="3.0" modelName="{id}" instantiationToken="{guid}" description="{desc}" author="fescycle project" version="{ver}" generationTool="fmi3-export (fescycle)" variableNamingConvention="flat">"#,
        id = M::MODEL_IDENTIFIER,
        guid = M::GUID,
        desc = xml_escape(M::DESCRIPTION),
        ver = env!("CARGO_PKG_VERSION"),
    );
    let _ = writeln!(
        s,
        r#"  <CoSimulation modelIdentifier="{}" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>"#,
        M::MODEL_IDENTIFIER
    );
    write_unit_definitions(&mut s, vars);
    write_type_definitions(&mut s, vars);
    let _ = writeln!(s, "  <LogCategories>");
    for (name, desc) in LOG_CATEGORIES {
        let _ = writeln!(
            s,
            "    <Category name=\"{name}\" description=\"{}\"/>",
            xml_escape(&fmi3_text(desc))
        );
    }
    let _ = writeln!(s, "  </LogCategories>");
    let _ = writeln!(
        s,
        r#"  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.005"/>"#
    );
    let _ = writeln!(s, "  <ModelVariables>");
    let _ = writeln!(
        s,
        "    <Float64 name=\"time\" valueReference=\"{}\" causality=\"independent\" variability=\"continuous\" description=\"Simulation time\"/>",
        time_vr(vars)
    );
    for v in vars {
        let initial = if v.initial_exact {
            " initial=\"exact\""
        } else {
            ""
        };
        let string = v.ty == VarType::String;
        let attrs = format!(
            "name=\"{}\" valueReference=\"{}\" causality=\"{}\" variability=\"{}\"{initial} description=\"{}\"{}",
            xml_escape(v.name),
            v.vr,
            v.causality.xml_name(),
            v.variability.xml_name(),
            xml_escape(v.description),
            type_attributes(v, !string)
        );
        // FMI 3.0 writes a String's start as a <Start> element.
        match start_text(&v.start).filter(|_| string) {
            Some(t) => {
                let _ = writeln!(s, "    <String {attrs}><Start value=\"{}\"/></String>", xml_escape(&t));
            }
            None => {
                let _ = writeln!(s, "    <{} {attrs}/>", element(v));
            }
        }
    }
    let _ = writeln!(s, "  </ModelVariables>");
    let _ = writeln!(s, "  <ModelStructure>");
    for v in vars.iter().filter(|v| v.causality == Causality::Output) {
        let _ = writeln!(s, "    <Output valueReference=\"{}\"/>", v.vr);
    }
    for (i, v) in vars
        .iter()
        .enumerate()
        .filter(|(_, v)| is_initial_unknown(v))
    {
        match initial_dependencies(vars, i) {
            Some(d) => {
                let d: Vec<String> = d.iter().map(|k| vars[k - 1].vr.to_string()).collect();
                let _ = writeln!(
                    s,
                    "    <InitialUnknown valueReference=\"{}\" dependencies=\"{}\"/>",
                    v.vr,
                    d.join(" ")
                );
            }
            None => {
                let _ = writeln!(s, "    <InitialUnknown valueReference=\"{}\"/>", v.vr);
            }
        }
    }
    let _ = writeln!(s, "  </ModelStructure>");
    write_modes(&mut s, vars);
    let _ = writeln!(s, "</fmiModelDescription>");
    s
}

/// `<TypeDefinitions>`: one `<Float64Type>` (... `<EnumerationType>` with its items) per
/// declared type of the table.
fn write_type_definitions(s: &mut String, vars: &[Variable]) {
    let mut seen = BTreeSet::new();
    let types: Vec<&Variable> = vars
        .iter()
        .filter(|v| !v.declared_type.is_empty() && seen.insert(v.declared_type))
        .collect();
    if types.is_empty() {
        return;
    }
    let _ = writeln!(s, "  <TypeDefinitions>");
    for v in types {
        let name = xml_escape(v.declared_type);
        if v.enumeration {
            let _ = writeln!(s, "    <EnumerationType name=\"{name}\">");
            write_items(s, v.items, "      ");
            let _ = writeln!(s, "    </EnumerationType>");
        } else {
            let unit = if v.unit.is_empty() {
                String::new()
            } else {
                format!(" unit=\"{}\"", xml_escape(v.unit))
            };
            let _ = writeln!(s, "    <{}Type name=\"{name}\"{unit}/>", element(v));
        }
    }
    let _ = writeln!(s, "  </TypeDefinitions>");
}

/// `<Annotations><Annotation type="fescycle"><Modes>`: the named values of each Integer mode
/// parameter, as the FMI 2.0 file's `VendorAnnotations` carries them.
fn write_modes(s: &mut String, vars: &[Variable]) {
    if mode_variables(vars).next().is_none() {
        return;
    }
    let _ = writeln!(s, "  <Annotations>");
    let _ = writeln!(s, "    <Annotation type=\"{TOOL}\">");
    write_modes_element(s, vars);
    let _ = writeln!(s, "    </Annotation>");
    let _ = writeln!(s, "  </Annotations>");
}
