//! The committed OpenAPI document is what the code generates.

#[test]
fn committed_openapi_json_is_fresh() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/openapi/openapi.json");
    let committed = std::fs::read_to_string(path).unwrap_or_default();
    let generated = geardyn::api::openapi_json_text();
    assert!(
        committed == generated,
        "openapi/openapi.json is stale (or missing): regenerate it with \
         `cargo run --bin gen-openapi` and commit it"
    );
}

#[test]
fn every_operation_and_line_type_is_described() {
    let doc: serde_json::Value = serde_json::from_str(&geardyn::api::openapi_json_text()).unwrap();
    let schemas = &doc["components"]["schemas"];
    for name in [
        "SimulationSpec",
        "SimulationResult",
        "SweepSpec",
        "SweepLine",
        "SweepPoint",
        "SweepSummary",
        "ImpactMapSpec",
        "ImpactMapResult",
        "ImpactMapLine",
        "Problem",
        "Health",
    ] {
        assert!(schemas.get(name).is_some(), "{name} is in the document");
    }
    // Doc comments become descriptions.
    let omega = &schemas["GearPair"]["properties"]["omega"]["description"];
    assert!(omega.as_str().unwrap().contains("0 < Ω ≤ 20"), "{omega}");
    let sweep = &doc["paths"]["/v1/sweeps"]["post"]["responses"]["200"]["content"];
    assert!(sweep.get("application/x-ndjson").is_some());
}

/// What client generators need (see `src/api/openapi_clean.rs`): no object-valued default on
/// a composite or `$ref` schema, and no tagged object inline in a `oneOf` (tagged unions are
/// `oneOf`s of `$ref`s with a discriminator; the NDJSON line unions are checked by name).
#[test]
fn document_is_generator_clean() {
    let doc: serde_json::Value = serde_json::from_str(&geardyn::api::openapi_json_text()).unwrap();
    let mut faults = Vec::new();
    walk(&doc, "#", &mut faults);
    assert!(faults.is_empty(), "{faults:#?}");
    // The line unions are discriminated by `type`, each line type a component.
    let schemas = &doc["components"]["schemas"];
    for (union, tags) in [
        ("SweepLine", ["point", "done", "error"]),
        ("ImpactMapLine", ["row", "summary", "error"]),
    ] {
        let d = &schemas[union]["discriminator"];
        assert_eq!(d["propertyName"], "type", "{union}");
        for tag in tags {
            let target = d["mapping"][tag].as_str().expect("mapped");
            let name = target.trim_start_matches("#/components/schemas/");
            let props = &schemas[name]["allOf"][1]["properties"]["type"]["enum"];
            assert_eq!(props[0], tag, "{union}.{tag} → {name}");
        }
    }
    // The paper preset is still documented on `model`, as an example.
    let model = &schemas["SimulationSpec"]["properties"]["model"];
    assert!(model.get("default").is_none());
    assert_eq!(model["examples"][0]["omega"], 0.7);
    assert_eq!(model["examples"][0]["stiffness"]["contact_ratio"], 1.68);
}

fn walk(v: &serde_json::Value, at: &str, faults: &mut Vec<String>) {
    use serde_json::Value;
    match v {
        Value::Object(m) => {
            let composite = ["oneOf", "allOf", "anyOf", "$ref", "properties"]
                .iter()
                .any(|k| m.contains_key(*k));
            if composite && matches!(m.get("default"), Some(Value::Object(_) | Value::Array(_))) {
                faults.push(format!("{at}: object-valued default on a composite schema"));
            }
            if let Some(Value::Array(items)) = m.get("oneOf") {
                let tagged_inline = items
                    .iter()
                    .any(|i| i.get("$ref").is_none() && (i.get("allOf").is_some() || has_tag(i)));
                if tagged_inline {
                    faults.push(format!("{at}: a oneOf with an inline tagged member"));
                }
            }
            for (k, v) in m {
                walk(v, &format!("{at}/{k}"), faults);
            }
        }
        Value::Array(a) => {
            for (i, v) in a.iter().enumerate() {
                walk(v, &format!("{at}/{i}"), faults);
            }
        }
        _ => {}
    }
}

/// An object with a required property holding a one-value string enum (a serde tag).
fn has_tag(v: &serde_json::Value) -> bool {
    let required = v["required"].as_array().cloned().unwrap_or_default();
    v["properties"].as_object().is_some_and(|props| {
        props.iter().any(|(name, p)| {
            required.contains(&serde_json::Value::String(name.clone()))
                && p["enum"].as_array().is_some_and(|e| e.len() == 1)
        })
    })
}
