//! One pass over the generated OpenAPI document that makes it readable by client
//! generators (openapi-python-client, openapi-typescript) without per-field attributes.
//!
//! utoipa derives two shapes those tools reject or type poorly, and this pass rewrites both,
//! for every schema in `components`, so that a new type needs nothing beyond its usual
//! derives:
//!
//! - **Object-valued defaults on composite schemas.** A struct with `#[serde(default)]`
//!   gives each field its `Default` value as `default`; on a field whose type is itself a
//!   schema (`model: GearPair`, `solver: SolverSettings`) that is a whole object on a
//!   `oneOf: [{$ref}]` wrapper, which openapi-python-client refuses ("ModelProperty cannot
//!   have a default value") and then drops every endpoint using the type. Such a default
//!   becomes the wrapper's `examples` entry; scalar defaults (enum values) and defaults on
//!   leaf fields (numbers, arrays of numbers) stay `default`. The field's doc comment should
//!   still say what the default is ("defaults to the paper preset").
//! - **Internally or adjacently tagged enums** (`#[serde(tag = "type")]`, `tag = "kind"`):
//!   utoipa writes a `oneOf` of inline objects (or of `allOf: [{$ref}, {tag}]` for newtype
//!   variants), which openapi-python-client cannot put in a union ("Invalid property in
//!   union") and which no tool can discriminate. Each variant becomes a component named
//!   `<Enum><Variant>` (`SweepLinePoint`, `MeshStiffnessRectangular`), the union a `oneOf` of
//!   `$ref`s with a `discriminator` on the tag and its `mapping`. A variant is recognised by a
//!   required property holding a one-value string `enum`, the same property in every
//!   variant; a name that would collide with an existing component is a panic (a test runs
//!   this pass), so rename the enum or the variant.
//!
//! So a new spec or NDJSON line type is generator-clean when it is an ordinary struct or a
//! tagged enum (never `#[serde(untagged)]` over objects, which no generator can tell apart).
//! `tests/http_openapi.rs` checks the document's invariants and `.ci/run` runs both
//! generators on `openapi/openapi.json`, failing on any warning or dropped endpoint.

use std::collections::BTreeMap;

use serde_json::Value;
use utoipa::openapi::schema::{ArrayItems, Discriminator, Schema};
use utoipa::openapi::{OpenApi, Ref, RefOr};

/// Applies both rewrites to every component schema (see the module documentation).
pub fn make_generator_clean(doc: &mut OpenApi) {
    let Some(components) = doc.components.as_mut() else {
        return;
    };
    let mut hoisted: BTreeMap<String, RefOr<Schema>> = BTreeMap::new();
    for (name, schema) in components.schemas.iter_mut() {
        if let RefOr::T(Schema::OneOf(one_of)) = schema {
            let Some((tag, values)) = union_tag(&one_of.items) else {
                continue;
            };
            let mut mapping = BTreeMap::new();
            for (item, value) in one_of.items.iter_mut().zip(values) {
                let variant = format!("{name}{}", pascal_case(&value));
                let reference = format!("#/components/schemas/{variant}");
                let inline = std::mem::replace(item, RefOr::Ref(Ref::new(reference.clone())));
                mapping.insert(value, reference);
                assert!(
                    hoisted.insert(variant.clone(), inline).is_none(),
                    "two variants of {name} are both named {variant}"
                );
            }
            let mut discriminator = Discriminator::new(tag);
            discriminator.mapping = mapping;
            one_of.discriminator = Some(discriminator);
        }
    }
    for (variant, schema) in hoisted {
        assert!(
            !components.schemas.contains_key(&variant),
            "the tagged-union variant {variant} collides with a component of that name"
        );
        components.schemas.insert(variant, schema);
    }
    for schema in components.schemas.values_mut() {
        move_object_defaults(schema);
    }
}

/// The tag property shared by every item and each item's tag value, when every item is a
/// tagged object (inline, or `allOf` with the tag object beside a `$ref`) with distinct
/// values. The first candidate of the first item that every item has is the tag.
fn union_tag(items: &[RefOr<Schema>]) -> Option<(String, Vec<String>)> {
    let tags: Vec<Vec<(String, String)>> = items
        .iter()
        .map(|item| match item {
            RefOr::T(Schema::Object(o)) => Some(object_tags(o)),
            RefOr::T(Schema::AllOf(all)) => Some(
                all.items
                    .iter()
                    .flat_map(|i| match i {
                        RefOr::T(Schema::Object(o)) => object_tags(o),
                        _ => Vec::new(),
                    })
                    .collect(),
            ),
            _ => None,
        })
        .collect::<Option<_>>()?;
    tags.first()?.iter().find_map(|(tag, _)| {
        let values: Vec<String> = tags
            .iter()
            .map(|t| t.iter().find(|(p, _)| p == tag).map(|(_, v)| v.clone()))
            .collect::<Option<_>>()?;
        let distinct = values
            .iter()
            .enumerate()
            .all(|(i, v)| !values[..i].contains(v));
        distinct.then(|| (tag.clone(), values))
    })
}

/// The `(property, value)` pairs of an object's required one-value string enums.
fn object_tags(o: &utoipa::openapi::schema::Object) -> Vec<(String, String)> {
    o.properties
        .iter()
        .filter(|(name, _)| o.required.contains(name))
        .filter_map(|(name, p)| match p {
            RefOr::T(Schema::Object(p)) => match p.enum_values.as_deref() {
                Some([Value::String(v)]) => Some((name.clone(), v.clone())),
                _ => None,
            },
            _ => None,
        })
        .collect()
}

/// Moves object-valued defaults of composite schemas (and of object schemas) into
/// `examples`, recursively.
fn move_object_defaults(schema: &mut RefOr<Schema>) {
    let RefOr::T(schema) = schema else {
        return;
    };
    fn to_examples(default: &mut Option<Value>, examples: &mut Vec<Value>) {
        if matches!(default, Some(Value::Object(_) | Value::Array(_))) {
            examples.insert(0, default.take().expect("matched Some"));
        }
    }
    match schema {
        Schema::OneOf(s) => {
            to_examples(&mut s.default, &mut s.examples);
            s.items.iter_mut().for_each(move_object_defaults);
        }
        Schema::AllOf(s) => {
            to_examples(&mut s.default, &mut s.examples);
            s.items.iter_mut().for_each(move_object_defaults);
        }
        Schema::AnyOf(s) => {
            to_examples(&mut s.default, &mut s.examples);
            s.items.iter_mut().for_each(move_object_defaults);
        }
        Schema::Object(o) => {
            if matches!(o.default, Some(Value::Object(_))) {
                to_examples(&mut o.default, &mut o.examples);
            }
            o.properties.values_mut().for_each(move_object_defaults);
        }
        Schema::Array(a) => {
            if let ArrayItems::RefOrSchema(items) = &mut a.items {
                move_object_defaults(items);
            }
        }
        _ => {}
    }
}

/// `gear_geometry` → `GearGeometry`, `steady-state` → `SteadyState`.
fn pascal_case(s: &str) -> String {
    s.split(['_', '-', ' ', '.'])
        .map(|w| {
            let mut c = w.chars();
            c.next()
                .map(|f| f.to_uppercase().chain(c).collect::<String>())
                .unwrap_or_default()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::pascal_case;

    #[test]
    fn variant_names_are_pascal_case() {
        assert_eq!(pascal_case("gear_geometry"), "GearGeometry");
        assert_eq!(pascal_case("steady-state"), "SteadyState");
        assert_eq!(pascal_case("point"), "Point");
    }
}
