//! A minimal reader of the ScalarVariable list of an FMI 2.0
//! modelDescription.xml: enough to connect FMUs by name and to find value
//! references in tests and masters. Not a validating parser.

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
        let index =
            attr(tag, "index").ok_or_else(|| format!("{element}: Unknown without index"))?.parse::<usize>().map_err(|e| format!("{element}: index: {e}"))?;
        let dependencies = match attr(tag, "dependencies") {
            None => None,
            Some(list) => Some(
                list.split_whitespace()
                    .map(|d| d.parse::<usize>().map_err(|e| format!("{element}: Unknown {index}: dependency {d:?}: {e}")))
                    .collect::<Result<Vec<_>, _>>()?,
            ),
        };
        out.push(Unknown { index, dependencies });
    }
    Ok(out)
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
        assert_eq!(ms.outputs, [Unknown { index: 3, dependencies: Some(vec![]) }, Unknown { index: 4, dependencies: None }]);
        assert_eq!(ms.initial_unknowns, [Unknown { index: 3, dependencies: Some(vec![1, 2]) }]);
        assert!(model_structure("<x/>").unwrap().outputs.is_empty());
        assert!(model_structure(r#"<ModelStructure><Outputs><Unknown index="a"/></Outputs></ModelStructure>"#).is_err());
    }
}
