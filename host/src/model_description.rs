//! A minimal reader of the variable list of an FMI 2.0 or FMI 3.0
//! modelDescription.xml: enough to connect FMUs by name and to find value
//! references in tests and masters. Not a validating parser.
//!
//! FMI 3.0 variables are read into the same [`ScalarVariable`] as FMI 2.0
//! ones (Float64 as Real, Int32 as Integer), and the FMI 3.0 ModelStructure
//! (value references) into the same 1-based indices as FMI 2.0's.

/// The base type of a scalar variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BaseType {
    Real,
    Integer,
    Boolean,
    String,
    Enumeration,
}

/// One `<ScalarVariable>` entry.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalarVariable {
    pub name: String,
    pub vr: u32,
    pub causality: String,
    pub variability: String,
    pub base_type: BaseType,
    /// The `start` attribute as written, if any.
    pub start: Option<String>,
    pub unit: Option<String>,
    /// The `min` and `max` attributes of the type element as written, if
    /// any (Real, Integer and Enumeration variables).
    pub min: Option<String>,
    pub max: Option<String>,
}

/// Value of attribute `name` inside one tag's text (`<X a="1" b="2">`).
fn attr(tag: &str, name: &str) -> Option<String> {
    let mut rest = tag;
    loop {
        let i = rest.find(name)?;
        let before_ok = i == 0 || rest.as_bytes()[i - 1].is_ascii_whitespace();
        let after = &rest[i + name.len()..];
        if before_ok && after.starts_with("=\"") {
            let v = &after[2..];
            return Some(unescape(&v[..v.find('"')?]));
        }
        rest = &rest[i + name.len()..];
    }
}

fn unescape(s: &str) -> String {
    s.replace("&lt;", "<").replace("&gt;", ">").replace("&quot;", "\"").replace("&apos;", "'").replace("&amp;", "&")
}

/// Every ScalarVariable of `xml`, in document order.
pub fn scalar_variables(xml: &str) -> Result<Vec<ScalarVariable>, String> {
    let mut out = Vec::new();
    let mut rest = xml;
    while let Some(i) = rest.find("<ScalarVariable") {
        rest = &rest[i..];
        let end = rest.find("</ScalarVariable>").or_else(|| rest.find("/>")).ok_or("unterminated ScalarVariable")?;
        let block = &rest[..end];
        let head_end = block.find('>').ok_or("unterminated ScalarVariable tag")?;
        let head = &block[..head_end];
        let name = attr(head, "name").ok_or("ScalarVariable without name")?;
        let vr = attr(head, "valueReference")
            .ok_or_else(|| format!("{name}: no valueReference"))?
            .parse::<u32>()
            .map_err(|e| format!("{name}: valueReference: {e}"))?;
        let body = &block[head_end..];
        let (base_type, tag) = [
            (BaseType::Real, "<Real"),
            (BaseType::Integer, "<Integer"),
            (BaseType::Boolean, "<Boolean"),
            (BaseType::String, "<String"),
            (BaseType::Enumeration, "<Enumeration"),
        ]
        .into_iter()
        .find_map(|(t, tag)| body.find(tag).map(|j| (t, &body[j..j + body[j..].find('>').unwrap_or(0)])))
        .ok_or_else(|| format!("{name}: no type element"))?;
        out.push(ScalarVariable {
            name,
            vr,
            causality: attr(head, "causality").unwrap_or_else(|| "local".into()),
            variability: attr(head, "variability").unwrap_or_else(|| "continuous".into()),
            base_type,
            start: attr(tag, "start"),
            unit: attr(tag, "unit"),
            min: attr(tag, "min"),
            max: attr(tag, "max"),
        });
        rest = &rest[end..];
    }
    Ok(out)
}

/// The FMI version of a modelDescription.xml (its `fmiVersion` attribute).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FmiVersion {
    V2,
    V3,
}

impl FmiVersion {
    /// The `fmiVersion` of `xml`: "2.0" or "3.x"; an error for anything else.
    pub fn of(xml: &str) -> Result<FmiVersion, String> {
        let start = xml.find("<fmiModelDescription").ok_or("no fmiModelDescription element")?;
        let tag = &xml[start..start + tag_len(&xml[start..]).ok_or("unterminated fmiModelDescription tag")?];
        match attr(tag, "fmiVersion").as_deref() {
            Some("2.0") => Ok(FmiVersion::V2),
            Some(v) if v.starts_with("3.") => Ok(FmiVersion::V3),
            Some(v) => Err(format!("fmiVersion {v:?} is not supported (2.0 or 3.0)")),
            None => Err("fmiModelDescription has no fmiVersion attribute".into()),
        }
    }
}

impl std::fmt::Display for FmiVersion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            FmiVersion::V2 => "2.0",
            FmiVersion::V3 => "3.0",
        })
    }
}

/// Length of the tag that `s` starts with, up to and including its `>`
/// (quoted attribute values may contain `>`).
fn tag_len(s: &str) -> Option<usize> {
    let mut quote = None;
    for (i, b) in s.bytes().enumerate() {
        match (quote, b) {
            (None, b'"' | b'\'') => quote = Some(b),
            (Some(q), _) if b == q => quote = None,
            (None, b'>') => return Some(i + 1),
            _ => {}
        }
    }
    None
}

/// The variables of `xml`, FMI 2.0 or FMI 3.0 (by its `fmiVersion`).
pub fn variables(xml: &str) -> Result<Vec<ScalarVariable>, String> {
    match FmiVersion::of(xml)? {
        FmiVersion::V2 => scalar_variables(xml),
        FmiVersion::V3 => variables3(xml),
    }
}

/// The element tags directly inside `<element>...</element>` of `xml`, each
/// with the text of its children (empty for a self-closing one).
fn children<'a>(xml: &'a str, element: &str) -> Result<Vec<(&'a str, &'a str)>, String> {
    let open = format!("<{element}>");
    let Some(i) = xml.find(&open) else { return Ok(Vec::new()) };
    let close = format!("</{element}>");
    let mut rest = &xml[i + open.len()..];
    let mut out = Vec::new();
    loop {
        let j = rest.find('<').ok_or_else(|| format!("unterminated {element}"))?;
        rest = &rest[j..];
        if rest.starts_with(&close) {
            return Ok(out);
        }
        if rest.starts_with("<!--") {
            rest = &rest[rest.find("-->").ok_or("unterminated comment")? + 3..];
            continue;
        }
        let n = tag_len(rest).ok_or_else(|| format!("{element}: unterminated tag"))?;
        let tag = &rest[..n];
        if tag.ends_with("/>") {
            out.push((tag, ""));
            rest = &rest[n..];
        } else {
            let name: String = tag[1..].chars().take_while(|c| c.is_ascii_alphanumeric()).collect();
            let end = format!("</{name}>");
            let k = rest.find(&end).ok_or_else(|| format!("{element}: unterminated {name}"))?;
            out.push((tag, &rest[n..k]));
            rest = &rest[k + end.len()..];
        }
    }
}

/// Every variable of the FMI 3.0 `xml`, in document order: Float64 read
/// as Real, Int32 as Integer, Boolean, String (start from its `<Start>`)
/// and Enumeration; an error for any other type (host exchanges no
/// other).
pub fn variables3(xml: &str) -> Result<Vec<ScalarVariable>, String> {
    let mut out = Vec::new();
    for (tag, body) in children(xml, "ModelVariables")? {
        let element: String = tag[1..].chars().take_while(|c| c.is_ascii_alphanumeric()).collect();
        let name = attr(tag, "name").ok_or_else(|| format!("{element} without name"))?;
        let base_type = match element.as_str() {
            "Float64" => BaseType::Real,
            "Int32" => BaseType::Integer,
            "Boolean" => BaseType::Boolean,
            "String" => BaseType::String,
            "Enumeration" => BaseType::Enumeration,
            t => {
                return Err(format!("{name}: type {t} is not supported (Float64, Int32, Boolean, String, Enumeration)"))
            }
        };
        let vr = attr(tag, "valueReference")
            .ok_or_else(|| format!("{name}: no valueReference"))?
            .parse::<u32>()
            .map_err(|e| format!("{name}: valueReference: {e}"))?;
        let start = attr(tag, "start")
            .or_else(|| body.find("<Start").and_then(|j| attr(&body[j..j + tag_len(&body[j..])?], "value")));
        out.push(ScalarVariable {
            name,
            vr,
            causality: attr(tag, "causality").unwrap_or_else(|| "local".into()),
            variability: attr(tag, "variability")
                .unwrap_or_else(|| if base_type == BaseType::Real { "continuous" } else { "discrete" }.into()),
            base_type,
            start,
            unit: attr(tag, "unit"),
            min: attr(tag, "min"),
            max: attr(tag, "max"),
        });
    }
    Ok(out)
}

/// One `<Unknown>` of ModelStructure: the 1-based index of the variable in
/// ModelVariables and its `dependencies` (`None` when the attribute is
/// absent, which FMI 2.0 reads as "depends on every known").
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Unknown {
    pub index: usize,
    pub dependencies: Option<Vec<usize>>,
}

/// The Outputs and InitialUnknowns lists of ModelStructure.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ModelStructure {
    pub outputs: Vec<Unknown>,
    pub initial_unknowns: Vec<Unknown>,
}

/// The `<Unknown>` elements inside `<element>...</element>` of `xml`.
fn unknowns(xml: &str, element: &str) -> Result<Vec<Unknown>, String> {
    let open = format!("<{element}>");
    let Some(i) = xml.find(&open) else { return Ok(Vec::new()) };
    let body = &xml[i + open.len()..];
    let body = &body[..body.find(&format!("</{element}>")).ok_or_else(|| format!("unterminated {element}"))?];
    let mut out = Vec::new();
    for piece in body.split("<Unknown").skip(1) {
        let tag = &piece[..piece.find('>').ok_or("unterminated Unknown")?];
        let index = attr(tag, "index")
            .ok_or_else(|| format!("{element}: Unknown without index"))?
            .parse::<usize>()
            .map_err(|e| format!("{element}: index: {e}"))?;
        let dependencies = match attr(tag, "dependencies") {
            None => None,
            Some(list) => Some(
                list.split_whitespace()
                    .map(|d| {
                        d.parse::<usize>().map_err(|e| format!("{element}: Unknown {index}: dependency {d:?}: {e}"))
                    })
                    .collect::<Result<Vec<_>, _>>()?,
            ),
        };
        out.push(Unknown { index, dependencies });
    }
    Ok(out)
}

/// The ModelStructure of the FMI 3.0 `xml` (`<Output>` and
/// `<InitialUnknown>` by value reference) as FMI 2.0's: every value
/// reference turned into the 1-based index of its variable in `variables`
/// (those of `xml`).
pub fn model_structure3(xml: &str, variables: &[ScalarVariable]) -> Result<ModelStructure, String> {
    let index = |vr: &str| -> Result<usize, String> {
        let vr = vr.parse::<u32>().map_err(|e| format!("ModelStructure: value reference {vr:?}: {e}"))?;
        variables
            .iter()
            .position(|v| v.vr == vr)
            .map(|i| i + 1)
            .ok_or_else(|| format!("ModelStructure: no variable has value reference {vr}"))
    };
    let mut ms = ModelStructure::default();
    for (tag, _) in children(xml, "ModelStructure")? {
        let list = if tag.starts_with("<Output ") {
            &mut ms.outputs
        } else if tag.starts_with("<InitialUnknown ") {
            &mut ms.initial_unknowns
        } else {
            continue;
        };
        let vr = attr(tag, "valueReference").ok_or("ModelStructure: an element without valueReference")?;
        let dependencies = match attr(tag, "dependencies") {
            None => None,
            Some(d) => Some(d.split_whitespace().map(index).collect::<Result<Vec<_>, _>>()?),
        };
        list.push(Unknown { index: index(&vr)?, dependencies });
    }
    Ok(ms)
}

/// The ModelStructure of `xml` (empty lists when there is none).
pub fn model_structure(xml: &str) -> Result<ModelStructure, String> {
    let Some(i) = xml.find("<ModelStructure") else { return Ok(ModelStructure::default()) };
    let ms = &xml[i..];
    Ok(ModelStructure { outputs: unknowns(ms, "Outputs")?, initial_unknowns: unknowns(ms, "InitialUnknowns")? })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_names_types_and_starts() {
        let xml = r#"<ModelVariables>
  <ScalarVariable name="v_veh" valueReference="100" causality="output" variability="continuous" initial="calculated">
    <Real unit="m/s"/>
  </ScalarVariable>
  <ScalarVariable name="sync_cmd" valueReference="6" description="a &lt; b" causality="input" variability="discrete">
    <Integer min="0" max="2" start="1"/>
  </ScalarVariable>
</ModelVariables>"#;
        let v = scalar_variables(xml).unwrap();
        assert_eq!(v.len(), 2);
        assert_eq!(v[0].name, "v_veh");
        assert_eq!(v[0].vr, 100);
        assert_eq!(v[0].base_type, BaseType::Real);
        assert_eq!(v[0].unit.as_deref(), Some("m/s"));
        assert_eq!(v[1].base_type, BaseType::Integer);
        assert_eq!(v[1].start.as_deref(), Some("1"));
        assert_eq!(v[1].causality, "input");
        assert_eq!((v[0].min.as_deref(), v[0].max.as_deref()), (None, None));
        assert_eq!((v[1].min.as_deref(), v[1].max.as_deref()), (Some("0"), Some("2")));
    }

    #[test]
    fn reads_fmi3_variables_and_structure() {
        let xml = r#"<fmiModelDescription fmiVersion="3.0" instantiationToken="{t}">
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <!-- a comment -->
    <Int32 name="mode" valueReference="7" description="a &gt; b" causality="output" variability="discrete"
      min="1" max="12"/>
    <String name="file" valueReference="10" causality="parameter" variability="fixed"><Start value="x.csv"/></String>
    <Boolean name="on" valueReference="3" causality="input" start="true"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="7" dependencies="3"/>
    <InitialUnknown valueReference="7"/>
  </ModelStructure>
</fmiModelDescription>"#;
        assert_eq!(FmiVersion::of(xml), Ok(FmiVersion::V3));
        let v = variables(xml).unwrap();
        let got: Vec<_> = v.iter().map(|v| (v.name.as_str(), v.vr, v.base_type, v.start.as_deref())).collect();
        assert_eq!(
            got,
            [
                ("time", 0, BaseType::Real, None),
                ("mode", 7, BaseType::Integer, None),
                ("file", 10, BaseType::String, Some("x.csv")),
                ("on", 3, BaseType::Boolean, Some("true"))
            ]
        );
        assert_eq!(
            (v[1].min.as_deref(), v[1].max.as_deref(), v[1].causality.as_str()),
            (Some("1"), Some("12"), "output")
        );
        assert_eq!(v[3].variability, "discrete");
        let ms = model_structure3(xml, &v).unwrap();
        assert_eq!(ms.outputs, [Unknown { index: 2, dependencies: Some(vec![4]) }]);
        assert_eq!(ms.initial_unknowns, [Unknown { index: 2, dependencies: None }]);
        assert!(model_structure3(r#"<ModelStructure><Output valueReference="99"/></ModelStructure>"#, &v)
            .unwrap_err()
            .contains("99"));
        assert!(variables3("<ModelVariables><UInt8 name=\"u\" valueReference=\"1\"/></ModelVariables>")
            .unwrap_err()
            .contains("UInt8"));
        assert!(FmiVersion::of(r#"<fmiModelDescription fmiVersion="1.0">"#).unwrap_err().contains("1.0"));
        assert_eq!(FmiVersion::of(r#"<fmiModelDescription fmiVersion="2.0">"#), Ok(FmiVersion::V2));
    }

    #[test]
    fn reads_model_structure() {
        let xml = r#"<ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3" dependencies="1 2"/>
    </InitialUnknowns>
  </ModelStructure>"#;
        let ms = model_structure(xml).unwrap();
        assert_eq!(
            ms.outputs,
            [Unknown { index: 3, dependencies: Some(vec![]) }, Unknown { index: 4, dependencies: None }]
        );
        assert_eq!(ms.initial_unknowns, [Unknown { index: 3, dependencies: Some(vec![1, 2]) }]);
        assert!(model_structure("<x/>").unwrap().outputs.is_empty());
        let bad_index = r#"<ModelStructure><Outputs><Unknown index="a"/></Outputs></ModelStructure>"#;
        assert!(model_structure(bad_index).is_err());
    }
}
