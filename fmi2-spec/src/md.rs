//! The modelDescription.xml schema of FMI 2.0 (`fmi2ModelDescription.xsd`,
//! `fmi2ScalarVariable.xsd`, `fmi2Unit.xsd`, `fmi2VariableDependency.xsd`) as serde types read
//! with quick-xml: the elements and attributes an importer and an exporter check use, and the
//! `fescycle` tool's vendor annotation (the named values of mode parameters, [`ModesAnnotation`]).
//! Attribute defaults are the standard's (`causality` = local, `variability` = continuous,
//! display-unit `factor` = 1, `offset` = 0).

use crate::types::VarType;
use serde::Deserialize;

/// A parsed modelDescription.xml (the parts this project uses).
#[derive(Debug, Deserialize)]
pub struct ModelDescription {
    #[serde(rename = "@fmiVersion")]
    pub fmi_version: String,
    #[serde(rename = "@modelName")]
    pub model_name: String,
    #[serde(rename = "@guid")]
    pub guid: String,
    #[serde(rename = "CoSimulation")]
    pub co_simulation: Option<CoSimulation>,
    #[serde(rename = "UnitDefinitions")]
    pub unit_definitions: Option<UnitDefinitions>,
    #[serde(rename = "TypeDefinitions")]
    pub type_definitions: Option<TypeDefinitions>,
    #[serde(rename = "LogCategories")]
    pub log_categories: Option<LogCategories>,
    #[serde(rename = "VendorAnnotations")]
    pub vendor_annotations: Option<VendorAnnotations>,
    #[serde(rename = "ModelVariables")]
    pub model_variables: ModelVariables,
    #[serde(rename = "ModelStructure")]
    pub model_structure: ModelStructure,
}

#[derive(Debug, Deserialize)]
pub struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
    #[serde(rename = "@canGetAndSetFMUstate")]
    pub can_get_and_set_fmu_state: Option<bool>,
    #[serde(rename = "@canSerializeFMUstate")]
    pub can_serialize_fmu_state: Option<bool>,
    #[serde(rename = "@canNotUseMemoryManagementFunctions")]
    pub can_not_use_memory_management_functions: Option<bool>,
    #[serde(rename = "@providesDirectionalDerivative")]
    pub provides_directional_derivative: Option<bool>,
    #[serde(rename = "@canInterpolateInputs")]
    pub can_interpolate_inputs: Option<bool>,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    pub max_output_derivative_order: Option<u32>,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    pub can_handle_variable_communication_step_size: Option<bool>,
    #[serde(rename = "@needsExecutionTool")]
    pub needs_execution_tool: Option<bool>,
}

/// `<TypeDefinitions>`: named types a variable refers to with `declaredType`.
#[derive(Debug, Deserialize, Default)]
pub struct TypeDefinitions {
    #[serde(rename = "SimpleType", default)]
    pub simple_types: Vec<SimpleType>,
}

/// One `<SimpleType>`: its name and one type element with the defaults it declares.
#[derive(Debug, Deserialize)]
pub struct SimpleType {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "Real")]
    pub real: Option<TypeAttributes>,
    #[serde(rename = "Integer")]
    pub integer: Option<TypeAttributes>,
    #[serde(rename = "Boolean")]
    pub boolean: Option<TypeAttributes>,
    #[serde(rename = "String")]
    pub string: Option<TypeAttributes>,
    #[serde(rename = "Enumeration")]
    pub enumeration: Option<EnumerationType>,
}

impl SimpleType {
    /// The attributes its type element declares (an enumeration has none of these).
    pub fn attributes(&self) -> Option<&TypeAttributes> {
        self.real.as_ref().or(self.integer.as_ref()).or(self.boolean.as_ref()).or(self.string.as_ref())
    }
}

/// The `<Enumeration>` of a `<SimpleType>`: its items.
#[derive(Debug, Deserialize, Default)]
pub struct EnumerationType {
    #[serde(rename = "Item", default)]
    pub items: Vec<Item>,
}

/// One item of an enumeration.
#[derive(Debug, Deserialize)]
pub struct Item {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@value")]
    pub value: i32,
    #[serde(rename = "@description")]
    pub description: Option<String>,
}

/// `<VendorAnnotations>`: one `<Tool>` per tool, each with at most one child element
/// (`fmi2Annotation.xsd`); other tools' content is not read.
#[derive(Debug, Deserialize, Default)]
pub struct VendorAnnotations {
    #[serde(rename = "Tool", default)]
    pub tools: Vec<Tool>,
}

/// The name of the tool whose annotations this project writes and reads.
pub const TOOL: &str = "fescycle";

/// One `<Tool name="...">`. Only `<Modes>` is read, leniently (every attribute optional and
/// text), so that another tool's content of the same element names cannot fail the parse;
/// the reader of the `fescycle` tool's content checks it.
#[derive(Debug, Deserialize)]
pub struct Tool {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "Modes")]
    pub modes: Option<ModesAnnotation>,
}

/// `<Modes>` of the `fescycle` tool: the named values of Integer mode parameters.
#[derive(Debug, Deserialize, Default)]
pub struct ModesAnnotation {
    #[serde(rename = "Variable", default)]
    pub variables: Vec<ModeVariable>,
}

/// `<Variable name="law">` and its `<Item name="pid" value="1" description="..."/>`s.
#[derive(Debug, Deserialize)]
pub struct ModeVariable {
    #[serde(rename = "@name")]
    pub name: Option<String>,
    #[serde(rename = "Item", default)]
    pub items: Vec<ModeItem>,
}

/// One named value as written (checked by the reader).
#[derive(Debug, Deserialize)]
pub struct ModeItem {
    #[serde(rename = "@name")]
    pub name: Option<String>,
    #[serde(rename = "@value")]
    pub value: Option<String>,
    #[serde(rename = "@description")]
    pub description: Option<String>,
}

impl ModelDescription {
    /// The `<Modes>` of the `fescycle` tool's vendor annotation, if any.
    pub fn modes(&self) -> Option<&ModesAnnotation> {
        self.vendor_annotations.iter().flat_map(|v| v.tools.iter()).find(|t| t.name == TOOL).and_then(|t| t.modes.as_ref())
    }
}

#[derive(Debug, Deserialize, Default)]
pub struct UnitDefinitions {
    #[serde(rename = "Unit", default)]
    pub units: Vec<Unit>,
}

#[derive(Debug, Deserialize)]
pub struct Unit {
    #[serde(rename = "@name")]
    pub name: String,
    /// The unit in SI base units (exponents, factor, offset), if declared.
    #[serde(rename = "BaseUnit")]
    pub base_unit: Option<BaseUnit>,
    #[serde(rename = "DisplayUnit", default)]
    pub display_units: Vec<DisplayUnit>,
}

/// `<BaseUnit>`: value in SI = factor * value + offset, with the exponents of the SI base
/// units (and rad).
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
pub struct BaseUnit {
    #[serde(rename = "@kg", default)]
    pub kg: i32,
    #[serde(rename = "@m", default)]
    pub m: i32,
    #[serde(rename = "@s", default)]
    pub s: i32,
    #[serde(rename = "@A", default)]
    pub a: i32,
    #[serde(rename = "@K", default)]
    pub k: i32,
    #[serde(rename = "@mol", default)]
    pub mol: i32,
    #[serde(rename = "@cd", default)]
    pub cd: i32,
    #[serde(rename = "@rad", default)]
    pub rad: i32,
    #[serde(rename = "@factor", default = "one")]
    pub factor: f64,
    #[serde(rename = "@offset", default)]
    pub offset: f64,
}

#[derive(Debug, Deserialize)]
pub struct DisplayUnit {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@factor", default = "one")]
    pub factor: f64,
    #[serde(rename = "@offset", default)]
    pub offset: f64,
}

fn one() -> f64 {
    1.0
}

#[derive(Debug, Deserialize, Default)]
pub struct LogCategories {
    #[serde(rename = "Category", default)]
    pub categories: Vec<Category>,
}

#[derive(Debug, Deserialize)]
pub struct Category {
    #[serde(rename = "@name")]
    pub name: String,
}

#[derive(Debug, Deserialize)]
pub struct ModelVariables {
    #[serde(rename = "ScalarVariable", default)]
    pub variables: Vec<ScalarVariable>,
}

#[derive(Debug, Deserialize)]
pub struct ScalarVariable {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    #[serde(rename = "@causality")]
    pub causality: Option<String>,
    #[serde(rename = "@variability")]
    pub variability: Option<String>,
    #[serde(rename = "@initial")]
    pub initial: Option<String>,
    #[serde(rename = "@description")]
    pub description: Option<String>,
    #[serde(rename = "Real")]
    pub real: Option<TypeAttributes>,
    #[serde(rename = "Integer")]
    pub integer: Option<TypeAttributes>,
    #[serde(rename = "Boolean")]
    pub boolean: Option<TypeAttributes>,
    #[serde(rename = "String")]
    pub string: Option<TypeAttributes>,
    /// An enumeration variable (exchanged through fmi2Get/SetInteger); its items are those of
    /// its `declaredType`.
    #[serde(rename = "Enumeration")]
    pub enumeration: Option<TypeAttributes>,
}

impl ScalarVariable {
    /// The base type and its attributes (an `Enumeration` is exchanged as `Integer`).
    pub fn typed(&self) -> Option<(VarType, &TypeAttributes)> {
        [
            (VarType::Real, &self.real),
            (VarType::Integer, &self.integer),
            (VarType::Boolean, &self.boolean),
            (VarType::String, &self.string),
            (VarType::Integer, &self.enumeration),
        ]
        .into_iter()
        .find_map(|(t, a)| a.as_ref().map(|a| (t, a)))
    }
    /// Causality with the FMI default `local`.
    pub fn causality(&self) -> &str {
        self.causality.as_deref().unwrap_or("local")
    }
    /// Variability with the FMI default `continuous`.
    pub fn variability(&self) -> &str {
        self.variability.as_deref().unwrap_or("continuous")
    }
}

#[derive(Debug, Deserialize)]
pub struct TypeAttributes {
    #[serde(rename = "@start")]
    pub start: Option<String>,
    #[serde(rename = "@unit")]
    pub unit: Option<String>,
    #[serde(rename = "@displayUnit")]
    pub display_unit: Option<String>,
    /// `min` (Real, Integer): the smallest value the variable may take.
    #[serde(rename = "@min")]
    pub min: Option<String>,
    /// `max` (Real, Integer): the largest value the variable may take.
    #[serde(rename = "@max")]
    pub max: Option<String>,
    /// The name of a `<SimpleType>` whose attributes are the defaults of this variable's.
    #[serde(rename = "@declaredType")]
    pub declared_type: Option<String>,
}

#[derive(Debug, Deserialize, Default)]
pub struct ModelStructure {
    #[serde(rename = "Outputs")]
    pub outputs: Option<Unknowns>,
    #[serde(rename = "InitialUnknowns")]
    pub initial_unknowns: Option<Unknowns>,
}

#[derive(Debug, Deserialize, Default)]
pub struct Unknowns {
    #[serde(rename = "Unknown", default)]
    pub unknowns: Vec<Unknown>,
}

#[derive(Debug, Deserialize)]
pub struct Unknown {
    #[serde(rename = "@index")]
    pub index: usize,
    /// Indices (1-based) of the Knowns this Unknown depends on; absent: all of them.
    #[serde(rename = "@dependencies")]
    pub dependencies: Option<String>,
}

impl Unknown {
    /// The dependencies as indices; `None` when the attribute is absent (depends on all
    /// Knowns), `Some(vec![])` when it is empty.
    pub fn dependency_indices(&self) -> Option<Result<Vec<usize>, String>> {
        self.dependencies.as_ref().map(|d| {
            d.split_whitespace()
                .map(|t| t.parse::<usize>().map_err(|_| format!("dependency \"{t}\" of Unknown {} is not an index", self.index)))
                .collect()
        })
    }
}

/// The `fmiVersion` of a modelDescription (read alone, so that an FMI 3.0 description, whose
/// root lacks FMI 2.0's required attributes, can be named as such).
pub fn fmi_version(xml: &str) -> Option<String> {
    #[derive(Deserialize)]
    struct Root {
        #[serde(rename = "@fmiVersion")]
        fmi_version: Option<String>,
    }
    quick_xml::de::from_str::<Root>(xml).ok().and_then(|r| r.fmi_version)
}

/// Parse a modelDescription.xml.
pub fn parse(xml: &str) -> Result<ModelDescription, String> {
    quick_xml::de::from_str(xml).map_err(|e| format!("not a readable FMI 2.0 modelDescription: {}", redacted(&e.to_string())))
}

/// A parser's message without the file's text in it: serde and quick-xml quote what they
/// could not read (`invalid type: string "..."`); a quoted span longer than 40 characters, or
/// holding a line break or another control character, becomes `<text of N characters>`, and
/// the whole message is cut to 300 characters.
pub fn redacted(msg: &str) -> String {
    let hide = |t: &str| {
        let n = t.chars().count();
        if n > 40 || t.chars().any(char::is_control) {
            format!("<text of {n} characters>")
        } else {
            t.to_string()
        }
    };
    let mut out = String::new();
    let mut rest = msg;
    while let Some(open) = rest.find(['"', '`']) {
        let q = rest.as_bytes()[open] as char;
        out.push_str(&rest[..=open]);
        let after = &rest[open + 1..];
        match after.find(q) {
            Some(close) => {
                out.push_str(&hide(&after[..close]));
                out.push(q);
                rest = &after[close + 1..];
            }
            // An unclosed quote: what follows it is the file's text.
            None => {
                out.push_str(&hide(after));
                rest = "";
            }
        }
    }
    out.push_str(rest);
    if out.chars().count() > 300 {
        out = out.chars().take(300).collect::<String>() + "...";
    }
    out
}


#[cfg(test)]
mod tests {
    #[test]
    fn messages_do_not_quote_the_file() {
        let text = "root:x:0:0:root:/root:/bin/bash\ndaemon:x:1:1:daemon:/usr/sbin:/usr/sbin/nologin\n";
        let msg = super::parse(text).unwrap_err();
        assert!(!msg.contains("root:x") && !msg.contains("daemon"), "{msg}");
        assert_eq!(super::redacted("invalid type: string \"abc\", expected f64"), "invalid type: string \"abc\", expected f64");
        assert_eq!(super::redacted("unknown variant `a\nb`"), "unknown variant `<text of 3 characters>`");
        assert_eq!(super::redacted("x \"0123456789012345678901234567890123456789 and more"), "x \"<text of 49 characters>");
    }
}
