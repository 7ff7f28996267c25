//! An FMI 3.0 Co-Simulation modelDescription.xml (the parts of `fmi3ModelDescription.xsd`
//! a co-simulation master reads), as serde types over quick-xml, and its translation into
//! the FMI 2.0 description's types ([`to_fmi2`]), so that one [`ModelInfo`] serves both
//! versions and every later check (names, units, ranges, dependencies, mode items) is the
//! same code.
//!
//! What this master exchanges is scalar Float64, Int32, Boolean, String and Enumeration
//! variables (the FMI 2.0 types); anything else FMI 3.0 can declare is refused here, naming
//! the variable: arrays (`<Dimension>`), Float32, the 8-, 16- and 64-bit integers, Binary,
//! Clock, structural parameters, and an FMU without Co-Simulation. `time` (the independent
//! variable) is read and left out: a co-simulation master does not exchange it.

use crate::model_info::ModelInfo;
use fmi2_spec::md as v2;
use serde::Deserialize;
use std::collections::HashMap;

#[derive(Debug, Deserialize)]
struct ModelDescription {
    #[serde(rename = "@fmiVersion")]
    fmi_version: String,
    #[serde(rename = "@modelName")]
    model_name: String,
    #[serde(rename = "@instantiationToken")]
    instantiation_token: String,
    #[serde(rename = "CoSimulation")]
    co_simulation: Option<CoSimulation>,
    #[serde(rename = "UnitDefinitions")]
    unit_definitions: Option<v2::UnitDefinitions>,
    #[serde(rename = "TypeDefinitions")]
    type_definitions: Option<TypeDefinitions>,
    #[serde(rename = "LogCategories")]
    log_categories: Option<v2::LogCategories>,
    #[serde(rename = "ModelVariables", default)]
    model_variables: ModelVariables,
    #[serde(rename = "ModelStructure", default)]
    model_structure: ModelStructure,
    #[serde(rename = "Annotations")]
    annotations: Option<Annotations>,
}

#[derive(Debug, Deserialize)]
struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: String,
    #[serde(rename = "@needsExecutionTool")]
    needs_execution_tool: Option<bool>,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    can_handle_variable_communication_step_size: Option<bool>,
    #[serde(rename = "@canGetAndSetFMUState")]
    can_get_and_set_fmu_state: Option<bool>,
    #[serde(rename = "@canSerializeFMUState")]
    can_serialize_fmu_state: Option<bool>,
}

#[derive(Debug, Deserialize, Default)]
struct TypeDefinitions {
    #[serde(rename = "$value", default)]
    types: Vec<TypeDefinition>,
}

/// A type definition: its element name is the base type (`Float64Type`, ...).
#[derive(Debug, Deserialize)]
enum TypeDefinition {
    Float64Type(TypeAttrs),
    Int32Type(TypeAttrs),
    BooleanType(TypeAttrs),
    StringType(TypeAttrs),
    EnumerationType(EnumerationType),
    #[serde(other)]
    Other,
}

#[derive(Debug, Deserialize)]
struct TypeAttrs {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@unit")]
    unit: Option<String>,
    #[serde(rename = "@displayUnit")]
    display_unit: Option<String>,
    #[serde(rename = "@min")]
    min: Option<String>,
    #[serde(rename = "@max")]
    max: Option<String>,
}

#[derive(Debug, Deserialize)]
struct EnumerationType {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "Item", default)]
    items: Vec<v2::Item>,
}

#[derive(Debug, Deserialize, Default)]
struct ModelVariables {
    #[serde(rename = "$value", default)]
    variables: Vec<Variable>,
}

/// A variable: its element name is its type.
#[derive(Debug, Deserialize)]
enum Variable {
    Float64(Attrs),
    Int32(Attrs),
    Boolean(Attrs),
    String(Attrs),
    Enumeration(Attrs),
    Float32(Attrs),
    Int8(Attrs),
    UInt8(Attrs),
    Int16(Attrs),
    UInt16(Attrs),
    UInt32(Attrs),
    Int64(Attrs),
    UInt64(Attrs),
    Binary(Attrs),
    Clock(Attrs),
}

#[derive(Debug, Deserialize)]
struct Attrs {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@causality")]
    causality: Option<String>,
    #[serde(rename = "@variability")]
    variability: Option<String>,
    #[serde(rename = "@initial")]
    initial: Option<String>,
    #[serde(rename = "@description")]
    description: Option<String>,
    #[serde(rename = "@declaredType")]
    declared_type: Option<String>,
    #[serde(rename = "@start")]
    start: Option<String>,
    #[serde(rename = "@unit")]
    unit: Option<String>,
    #[serde(rename = "@displayUnit")]
    display_unit: Option<String>,
    #[serde(rename = "@min")]
    min: Option<String>,
    #[serde(rename = "@max")]
    max: Option<String>,
    /// `<Dimension>`: an array.
    #[serde(rename = "Dimension", default)]
    dimensions: Vec<Ignored>,
    /// `<Start value>` of a String (or Binary) variable.
    #[serde(rename = "Start", default)]
    starts: Vec<StartValue>,
}

#[derive(Debug, Deserialize)]
struct Ignored {}

#[derive(Debug, Deserialize)]
struct StartValue {
    #[serde(rename = "@value")]
    value: Option<String>,
}

#[derive(Debug, Deserialize, Default)]
struct ModelStructure {
    #[serde(rename = "$value", default)]
    entries: Vec<StructureEntry>,
}

#[derive(Debug, Deserialize)]
enum StructureEntry {
    Output(Unknown),
    InitialUnknown(Unknown),
    ContinuousStateDerivative(Ignored),
    ClockedState(Ignored),
    EventIndicator(Ignored),
}

#[derive(Debug, Deserialize)]
struct Unknown {
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    /// Value references of the Knowns it depends on; absent: all of them.
    #[serde(rename = "@dependencies")]
    dependencies: Option<String>,
}

#[derive(Debug, Deserialize, Default)]
struct Annotations {
    #[serde(rename = "Annotation", default)]
    annotations: Vec<Annotation>,
}

#[derive(Debug, Deserialize)]
struct Annotation {
    #[serde(rename = "@type")]
    kind: String,
    #[serde(rename = "Modes")]
    modes: Option<v2::ModesAnnotation>,
}

/// A parsed FMI 3.0 description: the FMI 2.0 types it translates into and what only FMI 3.0
/// says.
pub struct Description {
    pub md: v2::ModelDescription,
    /// The value references of Enumeration variables (exchanged as Int64 in FMI 3.0, as
    /// Integer by this master).
    pub enumerations: Vec<u32>,
}

/// Parse an FMI 3.0 modelDescription.xml and translate it ([`to_fmi2`]).
pub fn parse(xml: &str) -> Result<Description, String> {
    let md: ModelDescription = quick_xml::de::from_str(xml)
        .map_err(|e| format!("not a readable FMI 3.0 modelDescription: {}", v2::redacted(&e.to_string())))?;
    to_fmi2(md)
}

/// The [`ModelInfo`] of an FMI 3.0 description, and its Enumeration value references.
pub fn model_info(xml: &str) -> Result<(ModelInfo, Vec<u32>), String> {
    let d = parse(xml)?;
    Ok((ModelInfo::from_model_description(&d.md)?, d.enumerations))
}

fn unsupported(name: &str, what: &str) -> String {
    format!(
        "variable '{}' is {what}, which fescycle does not exchange (it exchanges scalar Float64, Int32, Boolean, String and Enumeration variables)",
        crate::clip::clip(name)
    )
}

fn to_fmi2(md: ModelDescription) -> Result<Description, String> {
    if !md.fmi_version.trim().starts_with("3.") {
        return Err(format!("fmiVersion is \"{}\", not 3.x", crate::clip::clip(&md.fmi_version)));
    }
    let Some(cs) = md.co_simulation else {
        return Err("it has no <CoSimulation> element (not a Co-Simulation FMU)".into());
    };
    // Type definitions as FMI 2.0 SimpleTypes.
    let mut simple_types = Vec::new();
    for t in md.type_definitions.unwrap_or_default().types {
        let attrs = |a: TypeAttrs| (a.name.clone(), v2::TypeAttributes { start: None, unit: a.unit, display_unit: a.display_unit, min: a.min, max: a.max, declared_type: None });
        let (name, real, integer, boolean, string, enumeration) = match t {
            TypeDefinition::Float64Type(a) => { let (n, a) = attrs(a); (n, Some(a), None, None, None, None) }
            TypeDefinition::Int32Type(a) => { let (n, a) = attrs(a); (n, None, Some(a), None, None, None) }
            TypeDefinition::BooleanType(a) => { let (n, a) = attrs(a); (n, None, None, Some(a), None, None) }
            TypeDefinition::StringType(a) => { let (n, a) = attrs(a); (n, None, None, None, Some(a), None) }
            TypeDefinition::EnumerationType(e) => (e.name, None, None, None, None, Some(v2::EnumerationType { items: e.items })),
            // A type of a kind this master does not exchange: a variable that declares it is
            // refused below (by its own element name).
            TypeDefinition::Other => continue,
        };
        simple_types.push(v2::SimpleType { name, real, integer, boolean, string, enumeration });
    }
    let mut variables = Vec::new();
    let mut enumerations = Vec::new();
    for v in md.model_variables.variables {
        let (kind, a) = match v {
            Variable::Float64(a) => ("Float64", a),
            Variable::Int32(a) => ("Int32", a),
            Variable::Boolean(a) => ("Boolean", a),
            Variable::String(a) => ("String", a),
            Variable::Enumeration(a) => ("Enumeration", a),
            Variable::Float32(a) => return Err(unsupported(&a.name, "a Float32")),
            Variable::Int8(a) => return Err(unsupported(&a.name, "an Int8")),
            Variable::UInt8(a) => return Err(unsupported(&a.name, "a UInt8")),
            Variable::Int16(a) => return Err(unsupported(&a.name, "an Int16")),
            Variable::UInt16(a) => return Err(unsupported(&a.name, "a UInt16")),
            Variable::UInt32(a) => return Err(unsupported(&a.name, "a UInt32")),
            Variable::Int64(a) => return Err(unsupported(&a.name, "an Int64")),
            Variable::UInt64(a) => return Err(unsupported(&a.name, "a UInt64")),
            Variable::Binary(a) => return Err(unsupported(&a.name, "a Binary")),
            Variable::Clock(a) => return Err(unsupported(&a.name, "a Clock")),
        };
        if !a.dimensions.is_empty() {
            return Err(unsupported(&a.name, &format!("an array ({kind} with {} <Dimension>)", a.dimensions.len())));
        }
        match a.causality.as_deref() {
            Some("independent") => continue,
            Some("structuralParameter") => return Err(unsupported(&a.name, "a structural parameter (Configuration Mode)")),
            _ => {}
        }
        let start = if kind == "String" { a.starts.into_iter().next().and_then(|s| s.value) } else { a.start };
        let attrs = Some(v2::TypeAttributes { start, unit: a.unit, display_unit: a.display_unit, min: a.min, max: a.max, declared_type: a.declared_type });
        let mut sv = v2::ScalarVariable {
            name: a.name,
            value_reference: a.value_reference,
            causality: a.causality,
            variability: a.variability,
            initial: a.initial,
            description: a.description,
            real: None,
            integer: None,
            boolean: None,
            string: None,
            enumeration: None,
        };
        match kind {
            "Float64" => sv.real = attrs,
            "Int32" => sv.integer = attrs,
            "Boolean" => sv.boolean = attrs,
            "String" => sv.string = attrs,
            _ => {
                enumerations.push(sv.value_reference);
                sv.enumeration = attrs;
            }
        }
        variables.push(sv);
    }
    // ModelStructure by value reference -> by 1-based index into the variables kept.
    let index: HashMap<u32, usize> = variables.iter().enumerate().map(|(i, v)| (v.value_reference, i + 1)).collect();
    let unknown = |u: Unknown, what: &str| -> Result<v2::Unknown, String> {
        let at = *index.get(&u.value_reference).ok_or_else(|| format!("ModelStructure: {what} valueReference {} is no exchanged variable", u.value_reference))?;
        let dependencies = match u.dependencies {
            None => None,
            Some(d) => {
                let mut out = Vec::new();
                for t in d.split_whitespace() {
                    let vr: u32 = t.parse().map_err(|_| format!("ModelStructure: dependency \"{}\" of {what} {} is not a value reference", crate::clip::clip(t), u.value_reference))?;
                    // A dependency on `time` (left out) is no Known a master sets.
                    if let Some(i) = index.get(&vr) {
                        out.push(i.to_string());
                    }
                }
                Some(out.join(" "))
            }
        };
        Ok(v2::Unknown { index: at, dependencies })
    };
    let (mut outputs, mut initial) = (Vec::new(), Vec::new());
    for e in md.model_structure.entries {
        match e {
            StructureEntry::Output(u) => outputs.push(unknown(u, "Output")?),
            StructureEntry::InitialUnknown(u) => initial.push(unknown(u, "InitialUnknown")?),
            _ => {}
        }
    }
    let tools = md
        .annotations
        .unwrap_or_default()
        .annotations
        .into_iter()
        .map(|a| v2::Tool { name: a.kind, modes: a.modes })
        .collect();
    let md2 = v2::ModelDescription {
        fmi_version: md.fmi_version,
        model_name: md.model_name,
        guid: md.instantiation_token,
        co_simulation: Some(v2::CoSimulation {
            model_identifier: cs.model_identifier,
            can_get_and_set_fmu_state: cs.can_get_and_set_fmu_state,
            can_serialize_fmu_state: cs.can_serialize_fmu_state,
            can_not_use_memory_management_functions: Some(true),
            provides_directional_derivative: Some(false),
            can_interpolate_inputs: Some(false),
            max_output_derivative_order: Some(0),
            can_handle_variable_communication_step_size: cs.can_handle_variable_communication_step_size,
            needs_execution_tool: cs.needs_execution_tool,
        }),
        unit_definitions: md.unit_definitions,
        type_definitions: Some(v2::TypeDefinitions { simple_types }),
        log_categories: md.log_categories,
        vendor_annotations: Some(v2::VendorAnnotations { tools }),
        model_variables: v2::ModelVariables { variables },
        model_structure: v2::ModelStructure {
            outputs: Some(v2::Unknowns { unknowns: outputs }),
            initial_unknowns: Some(v2::Unknowns { unknowns: initial }),
        },
    };
    Ok(Description { md: md2, enumerations })
}
