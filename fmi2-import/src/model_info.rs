//! What a master needs to know of a model: its variables (name, value reference, type,
//! causality, variability, unit, display unit, start) and its unit definitions, read from a
//! parsed modelDescription.xml ([`ModelInfo::from_model_description`]) or assembled by a
//! caller that knows the model otherwise ([`ModelInfo::new`]), with the named values of mode
//! parameters ([`mode_items`]).
//!
//! Names are looked up here at set-up time only; a stepping loop works on value references.

use fmi2_spec::md::{ModelDescription, TypeAttributes, TOOL};
use fmi2_spec::{Causality, VarType, Variability};
use std::collections::HashMap;

/// One scalar variable.
#[derive(Clone, Debug, PartialEq)]
pub struct VarInfo {
    pub name: String,
    pub vr: u32,
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
    /// Unit as declared (`""` for none).
    pub unit: String,
    /// Display unit as declared (`""` for none).
    pub display_unit: String,
    /// Start value as written in the modelDescription.
    pub start: Option<String>,
    pub description: String,
    /// Declared `min` (Real and Integer variables), if any.
    pub min: Option<f64>,
    /// Declared `max`, if any.
    pub max: Option<f64>,
    /// The items (name, value) of an Enumeration variable (exchanged as Integer), or of an
    /// Integer mode parameter as the `fescycle` vendor annotation lists them
    /// ([`mode_items`]); empty otherwise.
    pub items: Vec<(String, i32)>,
    /// The `initial` attribute as written (`exact`, `approx`, `calculated`), if any.
    pub initial: Option<String>,
    /// For an InitialUnknown: the names of the Knowns its value in Initialization Mode
    /// depends on; `None`: all of them (no `dependencies` attribute, or not an
    /// InitialUnknown).
    pub initial_dependencies: Option<Vec<String>>,
}

impl VarInfo {
    /// Whether a master may set this variable before initialisation: parameters, inputs,
    /// and (FMI 2.0 section 2.2.7) any non-constant variable with `initial` = exact or approx,
    /// such as the start value of a continuous state.
    pub fn is_settable_before_init(&self) -> bool {
        matches!(self.causality, Causality::Parameter | Causality::Input)
            || (self.variability != Variability::Constant && matches!(self.initial.as_deref(), Some("exact" | "approx")))
    }

    /// The value of an enumeration item by its name.
    pub fn item(&self, name: &str) -> Option<i32> {
        self.items.iter().find(|i| i.0 == name).map(|i| i.1)
    }

    /// Whether `x` lies within the declared `[min, max]` (a missing bound does not limit).
    pub fn in_range(&self, x: f64) -> bool {
        self.min.is_none_or(|m| x >= m) && self.max.is_none_or(|m| x <= m)
    }

    /// `[min, max] unit` for messages.
    pub fn range_text(&self) -> String {
        let b = |x: Option<f64>, inf: &str| x.map(|v| format!("{v}")).unwrap_or_else(|| inf.to_string());
        let unit = if self.unit.is_empty() { String::new() } else { format!(" {}", self.unit) };
        format!("[{}, {}]{unit}", b(self.min, "-inf"), b(self.max, "inf"))
    }
}

/// A display unit of a unit: `display = factor * value + offset` (FMI 2.0 section 2.2.2).
#[derive(Clone, Debug, PartialEq)]
pub struct DisplayUnit {
    pub name: String,
    pub factor: f64,
    pub offset: f64,
}

/// The variables and units of one model.
#[derive(Clone, Debug)]
pub struct ModelInfo {
    pub model_identifier: String,
    pub guid: String,
    pub variables: Vec<VarInfo>,
    /// Unit name -> its display units.
    pub units: HashMap<String, Vec<DisplayUnit>>,
    /// `needsExecutionTool="true"`: the FMU needs an external tool to run.
    pub needs_execution_tool: bool,
    /// Unit name -> its definition in SI base units, where the modelDescription gives one.
    pub base_units: HashMap<String, fmi2_spec::md::BaseUnit>,
    by_name: HashMap<String, usize>,
}

fn causality_of(s: &str) -> Option<Causality> {
    // `independent` (time) is not settable or gettable by a co-simulation master in a useful
    // way; it is treated as local.
    Causality::from_xml(s).map(|c| if c == Causality::Independent { Causality::Local } else { c })
}

/// `Real`, `Integer`, ... as a message word.
pub fn type_name(t: VarType) -> &'static str {
    t.xml_name()
}

/// `parameter`, `input`, ... as a message word.
pub fn causality_name(c: Causality) -> &'static str {
    c.xml_name()
}

impl ModelInfo {
    /// From a parsed modelDescription.xml. Fails (with a message naming the variable) on a
    /// variable without a type element or with an unknown causality/variability.
    pub fn from_model_description(md: &ModelDescription) -> Result<Self, String> {
        // 3.x: an FMI 3.0 description translated by `crate::fmi3::md`.
        let v = md.fmi_version.trim();
        if v != "2.0" && !v.starts_with("3.") {
            return Err(format!("fmiVersion is \"{}\", this importer reads FMI 2.0 and 3.0", md.fmi_version));
        }
        let Some(cs) = &md.co_simulation else {
            return Err("it has no <CoSimulation> element (not a Co-Simulation FMU)".into());
        };
        let types: HashMap<&str, &fmi2_spec::md::SimpleType> =
            md.type_definitions.iter().flat_map(|t| t.simple_types.iter()).map(|t| (t.name.as_str(), t)).collect();
        // InitialUnknowns' dependencies, by ScalarVariable index (1-based), as names.
        let n = md.model_variables.variables.len();
        let name_at = |i: usize| md.model_variables.variables.get(i.wrapping_sub(1)).map(|v| v.name.clone());
        let mut deps: HashMap<usize, Vec<String>> = HashMap::new();
        for u in md.model_structure.initial_unknowns.iter().flat_map(|u| u.unknowns.iter()) {
            if let Some(d) = u.dependency_indices() {
                let d = d?;
                let names = d
                    .iter()
                    .map(|&i| name_at(i).ok_or_else(|| format!("InitialUnknowns: dependency {i} is outside 1..={n}")))
                    .collect::<Result<Vec<_>, _>>()?;
                deps.insert(u.index, names);
            }
        }
        let mut modes = mode_items(md)?;
        let mut variables = Vec::with_capacity(n);
        for (k, v) in md.model_variables.variables.iter().enumerate() {
            let bound = |t: Option<&String>, what: &str| -> Result<Option<f64>, String> {
                t.map(|t| {
                    t.trim().parse::<f64>().map_err(|_| format!("variable '{}' has a {what} \"{t}\" that is not a number", v.name))
                })
                .transpose()
            };
            let (ty, attrs) = v
                .typed()
                .ok_or_else(|| format!("variable '{}' has no Real/Integer/Boolean/String/Enumeration element", v.name))?;
            let declared = match &attrs.declared_type {
                Some(t) => Some(*types.get(t.as_str()).ok_or_else(|| {
                    format!("variable '{}' has declaredType \"{t}\", which <TypeDefinitions> does not define", v.name)
                })?),
                None => None,
            };
            if v.enumeration.is_some() && declared.and_then(|d| d.enumeration.as_ref()).is_none() {
                return Err(format!("enumeration variable '{}' needs a declaredType naming an <Enumeration> type", v.name));
            }
            let base = declared.and_then(|d| d.attributes());
            // An attribute of the variable, else its declared type's.
            let pick = |own: &Option<String>, of: fn(&TypeAttributes) -> &Option<String>| own.clone().or_else(|| base.and_then(|b| of(b).clone()));
            let causality = causality_of(v.causality())
                .ok_or_else(|| format!("variable '{}' has an unknown causality \"{}\"", v.name, v.causality()))?;
            let variability = Variability::from_xml(v.variability())
                .ok_or_else(|| format!("variable '{}' has an unknown variability \"{}\"", v.name, v.variability()))?;
            let min = pick(&attrs.min, |a| &a.min);
            let max = pick(&attrs.max, |a| &a.max);
            let enumeration_items: Option<Vec<(String, i32)>> =
                declared.and_then(|d| d.enumeration.as_ref()).map(|e| e.items.iter().map(|i| (i.name.clone(), i.value)).collect());
            let annotated = modes.remove(&v.name);
            if annotated.is_some() && (ty != VarType::Integer || v.enumeration.is_some()) {
                return Err(format!("the {TOOL} annotation lists items of '{}', which is not an Integer variable", v.name));
            }
            variables.push(VarInfo {
                name: v.name.clone(),
                vr: v.value_reference,
                ty,
                causality,
                variability,
                unit: pick(&attrs.unit, |a| &a.unit).unwrap_or_default(),
                display_unit: pick(&attrs.display_unit, |a| &a.display_unit).unwrap_or_default(),
                start: attrs.start.clone(),
                description: v.description.clone().unwrap_or_default(),
                min: bound(min.as_ref(), "min")?,
                max: bound(max.as_ref(), "max")?,
                items: enumeration_items.or(annotated).unwrap_or_default(),
                initial: v.initial.clone(),
                initial_dependencies: deps.remove(&(k + 1)),
            });
        }
        if let Some(name) = modes.keys().next() {
            return Err(format!("the {TOOL} annotation lists items of '{name}', which is not a variable of the model"));
        }
        let units = md
            .unit_definitions
            .iter()
            .flat_map(|u| u.units.iter())
            .map(|u| {
                let d = u
                    .display_units
                    .iter()
                    .map(|d| DisplayUnit { name: d.name.clone(), factor: d.factor, offset: d.offset })
                    .collect();
                (u.name.clone(), d)
            })
            .collect();
        let mut info = Self::new(cs.model_identifier.clone(), md.guid.clone(), variables, units);
        info.needs_execution_tool = cs.needs_execution_tool.unwrap_or(false);
        info.base_units = md
            .unit_definitions
            .iter()
            .flat_map(|u| u.units.iter())
            .filter_map(|u| Some((u.name.clone(), u.base_unit.clone()?)))
            .collect();
        Ok(info)
    }

    /// From its parts (e.g. a model the caller links directly).
    pub fn new(
        model_identifier: String,
        guid: String,
        variables: Vec<VarInfo>,
        units: HashMap<String, Vec<DisplayUnit>>,
    ) -> Self {
        let by_name = variables.iter().enumerate().map(|(i, v)| (v.name.clone(), i)).collect();
        ModelInfo { model_identifier, guid, variables, units, needs_execution_tool: false, base_units: HashMap::new(), by_name }
    }

    /// The variable called `name`.
    pub fn find(&self, name: &str) -> Option<&VarInfo> {
        self.by_name.get(name).map(|&i| &self.variables[i])
    }

    /// A "; did you mean ...?" hint for an unknown name (closest names by edit distance);
    /// none for a name longer than 128 bytes (no variable is near it, and the edit distance
    /// of a 10 MB name would take seconds per variable).
    pub fn hint(&self, name: &str) -> String {
        if name.len() > 128 {
            return String::new();
        }
        let mut scored: Vec<(usize, &str)> = self
            .variables
            .iter()
            .map(|v| (edit_distance(name, &v.name), v.name.as_str()))
            .filter(|(d, n)| *d <= (name.len().max(n.len()) / 3).max(2) || n.contains(name))
            .collect();
        scored.sort();
        let names: Vec<&str> = scored.iter().take(3).map(|s| s.1).collect();
        if names.is_empty() {
            String::new()
        } else {
            format!("; did you mean {}?", names.iter().map(|n| format!("'{n}'")).collect::<Vec<_>>().join(" or "))
        }
    }

    /// Convert `value` written in `unit` to the variable's own unit.
    ///
    /// `unit` may be the variable's unit itself, or one of that unit's display units
    /// (`value = (display - offset) / factor`). Errors list what is accepted.
    pub fn to_declared_unit(&self, var: &VarInfo, value: f64, unit: &str) -> Result<f64, UnitError> {
        if unit == var.unit {
            return Ok(value);
        }
        let displays = self.units.get(&var.unit).map(Vec::as_slice).unwrap_or(&[]);
        if let Some(d) = displays.iter().find(|d| d.name == unit) {
            if d.factor == 0.0 || !d.factor.is_finite() {
                return Err(UnitError { accepted: self.accepted_units(var) });
            }
            return Ok((value - d.offset) / d.factor);
        }
        Err(UnitError { accepted: self.accepted_units(var) })
    }

    /// The units a value for `var` may be written in.
    pub fn accepted_units(&self, var: &VarInfo) -> String {
        let mut acc: Vec<String> = Vec::new();
        if var.unit.is_empty() {
            acc.push("a plain number (the variable has no unit)".into());
        } else {
            acc.push(format!("'{}'", var.unit));
        }
        for d in self.units.get(&var.unit).into_iter().flatten() {
            acc.push(format!("'{}'", d.name));
        }
        acc.join(", ")
    }
}

/// A unit that does not fit a variable.
#[derive(Debug)]
pub struct UnitError {
    pub accepted: String,
}

/// The most items one mode parameter may have, and the longest item name (bytes).
pub const MAX_ITEMS: usize = 1000;
pub const MAX_ITEM_NAME: usize = 200;

/// The items of each Integer mode parameter, by variable name, from the `fescycle` tool's
/// `<VendorAnnotations>` (`<Modes><Variable name><Item name value description/>...`; other
/// tools' annotations are not read). A malformed entry (no or a repeated variable name, an item
/// without a name, a value that is not an integer, a repeated name or value, more than
/// [`MAX_ITEMS`] items or a name longer than [`MAX_ITEM_NAME`]) is an error naming it.
pub fn mode_items(md: &ModelDescription) -> Result<HashMap<String, Vec<(String, i32)>>, String> {
    let mut out = HashMap::new();
    let Some(modes) = md.modes() else { return Ok(out) };
    for var in &modes.variables {
        let Some(name) = var.name.as_deref().filter(|n| !n.is_empty()) else {
            return Err(format!("the {TOOL} annotation has a <Variable> without a name"));
        };
        let bad = |why: String| format!("the {TOOL} annotation of '{name}': {why}");
        if var.items.len() > MAX_ITEMS {
            return Err(bad(format!("{} items, more than {MAX_ITEMS}", var.items.len())));
        }
        let mut items: Vec<(String, i32)> = Vec::with_capacity(var.items.len());
        for (k, i) in var.items.iter().enumerate() {
            let item = i.name.as_deref().filter(|n| !n.is_empty()).ok_or_else(|| bad(format!("item {} has no name", k + 1)))?;
            if item.len() > MAX_ITEM_NAME {
                return Err(bad(format!("item {} has a name longer than {MAX_ITEM_NAME} bytes", k + 1)));
            }
            let text = i.value.as_deref().unwrap_or("");
            let value = text.trim().parse::<i32>().map_err(|_| bad(format!("item '{item}' has the value \"{text}\", not an integer")))?;
            if items.iter().any(|(n, v)| n == item || *v == value) {
                return Err(bad(format!("item '{item}' = {value} repeats a name or value")));
            }
            items.push((item.to_string(), value));
        }
        if out.insert(name.to_string(), items).is_some() {
            return Err(format!("the {TOOL} annotation lists '{name}' twice"));
        }
    }
    Ok(out)
}

/// Levenshtein distance (for "did you mean" hints).
pub fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for (i, ca) in a.chars().enumerate() {
        cur[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + (ca != cb) as usize).min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edit_distance_basics() {
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("crank_speed", "crank_speed"), 0);
    }

    #[test]
    fn mode_parameters_read_their_items_from_the_annotation() {
        let md = fmi2_spec::md::parse(include_str!("../../modelDescriptions/fes_controller.xml")).unwrap();
        let info = ModelInfo::from_model_description(&md).unwrap();
        let law = info.find("law").unwrap();
        assert_eq!(law.ty, VarType::Integer);
        assert_eq!((law.item("pid"), law.item("mamdani"), law.item("pattern"), law.item("fuzzy")), (Some(1), Some(2), Some(3), None));
        assert!(info.find("sample_period").unwrap().items.is_empty());
    }

    /// A minimal modelDescription with an Integer `law` and the given vendor annotations.
    fn with_annotation(annotations: &str) -> Result<ModelInfo, String> {
        let xml = format!(
            r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g"><CoSimulation modelIdentifier="m"/>{annotations}<ModelVariables>
            <ScalarVariable name="law" valueReference="0" causality="parameter" variability="fixed"><Integer start="1"/></ScalarVariable>
            <ScalarVariable name="gain" valueReference="1" causality="parameter" variability="fixed"><Real start="1"/></ScalarVariable>
            </ModelVariables><ModelStructure/></fmiModelDescription>"#
        );
        ModelInfo::from_model_description(&fmi2_spec::md::parse(&xml)?)
    }

    fn modes(variables: &str) -> String {
        format!(r#"<VendorAnnotations><Tool name="other"><Modes><Variable><Whatever/></Variable></Modes></Tool><Tool name="fescycle"><Modes>{variables}</Modes></Tool></VendorAnnotations>"#)
    }

    #[test]
    fn malformed_annotations_are_named_and_other_tools_ignored() {
        let ok = with_annotation(&modes(r#"<Variable name="law"><Item name="a" value="1"/><Item name="b" value=" 2 "/></Variable>"#)).unwrap();
        assert_eq!(ok.find("law").unwrap().items, vec![("a".to_string(), 1), ("b".to_string(), 2)]);
        let other = with_annotation(r#"<VendorAnnotations><Tool name="x"><Anything a="1"><Item/></Anything></Tool></VendorAnnotations>"#).unwrap();
        assert!(other.find("law").unwrap().items.is_empty());
        let cases = [
            (r#"<Variable name="law"><Item name="a" value="one"/></Variable>"#, "not an integer"),
            (r#"<Variable name="law"><Item value="1"/></Variable>"#, "has no name"),
            (r#"<Variable name="law"><Item name="a" value="1"/><Item name="a" value="2"/></Variable>"#, "repeats"),
            (r#"<Variable name="law"><Item name="a" value="1"/><Item name="b" value="1"/></Variable>"#, "repeats"),
            (r#"<Variable><Item name="a" value="1"/></Variable>"#, "without a name"),
            (r#"<Variable name="law"/><Variable name="law"/>"#, "twice"),
            (r#"<Variable name="gain"><Item name="a" value="1"/></Variable>"#, "not an Integer variable"),
            (r#"<Variable name="nope"><Item name="a" value="1"/></Variable>"#, "not a variable of the model"),
        ];
        for (xml, why) in cases {
            let e = with_annotation(&modes(xml)).unwrap_err();
            assert!(e.contains(why), "{xml}: {e}");
        }
        let many: String = (0..=MAX_ITEMS).map(|k| format!(r#"<Item name="i{k}" value="{k}"/>"#)).collect();
        let e = with_annotation(&modes(&format!(r#"<Variable name="law">{many}</Variable>"#))).unwrap_err();
        assert!(e.contains("more than 1000"), "{e}");
        let long = "n".repeat(MAX_ITEM_NAME + 1);
        let e = with_annotation(&modes(&format!(r#"<Variable name="law"><Item name="{long}" value="1"/></Variable>"#))).unwrap_err();
        assert!(e.contains("longer than"), "{e}");
    }

    #[test]
    fn display_units_convert_and_names_get_hints() {
        let md = fmi2_spec::md::parse(include_str!("../../modelDescriptions/fes_controller.xml")).unwrap();
        let info = ModelInfo::from_model_description(&md).unwrap();
        let v = info.find("cadence_reference").expect("cadence_reference exists").clone();
        assert_eq!(v.unit, "rad/s");
        let x = info.to_declared_unit(&v, 35.0, "rpm").unwrap();
        assert!((x - 35.0 * std::f64::consts::PI / 30.0).abs() < 1e-12);
        assert_eq!(info.to_declared_unit(&v, 2.0, "rad/s").unwrap(), 2.0);
        let e = info.to_declared_unit(&v, 2.0, "kg").unwrap_err();
        assert!(e.accepted.contains("'rpm'"), "{}", e.accepted);
        assert!(info.hint("cadence_referense").contains("cadence_reference"));
    }
}
