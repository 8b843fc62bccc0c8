//! `summary.json` of `gspm run` and `gspm assess` against `docs/summary.schema.json`, with a
//! validator of the part of JSON Schema that file uses (`type`, `const`, `enum`, `minimum`,
//! `required`, `properties`, `additionalProperties`, `items`, `anyOf`, local `$ref`): a run's
//! and an assessment's summaries are valid, and a summary with a field wrong (an assessment's
//! unknown cost as 0, a missing field, a misspelt one, a wrong type) is not.

use super::assess_cli::{ASSESS_ST_FINAL, book_series_args};
use crate::cli::{Scratch, gspm_in};
use serde_json::{Value, json};
use std::fs;
use std::path::Path;

fn schema() -> Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/summary.schema.json");
    serde_json::from_str(&fs::read_to_string(path).unwrap()).unwrap()
}

fn type_matches(name: &str, v: &Value) -> bool {
    match name {
        "object" => v.is_object(),
        "array" => v.is_array(),
        "string" => v.is_string(),
        "boolean" => v.is_boolean(),
        "null" => v.is_null(),
        "number" => v.is_number(),
        "integer" => v.is_u64() || v.is_i64(),
        other => panic!("the schema names an unknown type {other}"),
    }
}

/// Why `v` (at `path`) does not satisfy `s`, in the document `root`; empty when it does.
fn violations(root: &Value, s: &Value, v: &Value, path: &str) -> Vec<String> {
    let mut out = Vec::new();
    let keys: Vec<&str> = s.as_object().unwrap().keys().map(String::as_str).collect();
    for key in keys {
        let rule = &s[key];
        match key {
            "$ref" => {
                let name = rule.as_str().unwrap().strip_prefix("#/$defs/").unwrap();
                out.extend(violations(root, &root["$defs"][name], v, path));
            }
            "anyOf" => {
                let each: Vec<Vec<String>> = rule
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|alt| violations(root, alt, v, path))
                    .collect();
                if each.iter().all(|e| !e.is_empty()) {
                    out.push(format!("{path}: matches no alternative: {each:?}"));
                }
            }
            "type" => {
                let names: Vec<&str> = match rule {
                    Value::String(t) => vec![t],
                    _ => rule
                        .as_array()
                        .unwrap()
                        .iter()
                        .map(|t| t.as_str().unwrap())
                        .collect(),
                };
                if !names.iter().any(|t| type_matches(t, v)) {
                    out.push(format!("{path}: {v} is not of type {rule}"));
                }
            }
            "const" if v != rule => out.push(format!("{path}: {v} is not {rule}")),
            "enum" if !rule.as_array().unwrap().contains(v) => {
                out.push(format!("{path}: {v} is not one of {rule}"));
            }
            "minimum" => {
                if let Some(x) = v.as_f64().filter(|x| *x < rule.as_f64().unwrap()) {
                    out.push(format!("{path}: {x} < {rule}"));
                }
            }
            "required" => {
                for name in rule.as_array().unwrap() {
                    let name = name.as_str().unwrap();
                    if v.is_object() && v.get(name).is_none() {
                        out.push(format!("{path}: missing {name}"));
                    }
                }
            }
            "properties" | "additionalProperties" => {
                let Some(object) = v.as_object() else {
                    continue;
                };
                let known = s.get("properties").and_then(Value::as_object);
                for (name, value) in object {
                    let at = format!("{path}.{name}");
                    match (known.and_then(|k| k.get(name)), key) {
                        (Some(sub), "properties") => out.extend(violations(root, sub, value, &at)),
                        (None, "additionalProperties") if *rule == json!(false) => {
                            out.push(format!("{at}: not in the schema"));
                        }
                        (None, "additionalProperties") if rule.is_object() => {
                            out.extend(violations(root, rule, value, &at));
                        }
                        _ => {}
                    }
                }
            }
            "items" => {
                for (k, item) in v.as_array().into_iter().flatten().enumerate() {
                    out.extend(violations(root, rule, item, &format!("{path}[{k}]")));
                }
            }
            _ => {}
        }
    }
    out
}

fn check(v: &Value) -> Vec<String> {
    let root = schema();
    violations(&root, &root, v, "summary")
}

/// A summary, what is wrong with it, and the edit that makes it so.
type WrongField<'a> = (&'a Value, &'static str, &'a dyn Fn(&mut Value));

fn run_ok(cwd: &Path, args: &[&str]) -> Value {
    let o = gspm_in(cwd, args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "gspm {}: {err}", args.join(" "));
    let out = args[args.iter().position(|a| *a == "--out").unwrap() + 1];
    serde_json::from_str(&fs::read_to_string(cwd.join(out).join("summary.json")).unwrap()).unwrap()
}

#[test]
fn run_and_assess_summaries_follow_the_schema_and_a_wrong_field_is_caught() {
    let s = Scratch::new("schema");
    let st = [
        "run",
        "shock-tube",
        "--scheme",
        "sph",
        "--particles",
        "400",
        "--out",
        "st",
    ];
    let run = run_ok(s.path(), &st);
    let function = run_ok(
        s.path(),
        &[
            "run",
            "discontinuous-function",
            "--scheme",
            "cspm",
            "--out",
            "f",
        ],
    );
    let tnt = run_ok(
        s.path(),
        &[
            "run",
            "tnt-slab",
            "--scheme",
            "gspm",
            "--particles",
            "40",
            "--out",
            "tnt",
        ],
    );
    let assessed = run_ok(s.path(), &ASSESS_ST_FINAL);
    let series = run_ok(s.path(), &book_series_args(&[400, 800, 1600]));
    for (name, summary) in [
        ("run", &run),
        ("function", &function),
        ("tnt", &tnt),
        ("assess", &assessed),
        ("series", &series),
    ] {
        assert_eq!(check(summary), Vec::<String>::new(), "{name}: {summary}");
        assert_eq!(summary["schema_version"], 1, "{name}");
    }
    // the costs an assessment does not know are null, never 0
    for key in ["steps", "wall_seconds", "pair_interactions"] {
        assert_eq!(assessed[key], Value::Null, "{key}");
        assert!(
            run[key].as_f64().is_some_and(|x| x > 0.0),
            "run's {key}: {}",
            run[key]
        );
    }
    let wrong = |base: &Value, edit: &dyn Fn(&mut Value)| {
        let mut v = base.clone();
        edit(&mut v);
        check(&v)
    };
    assert!(
        assessed["regions"]["fields"]["rho"].is_array(),
        "{assessed}"
    );
    let cases: [WrongField; 12] = [
        (&assessed, "a region without its L1 part", &|v| {
            v["regions"]["fields"]["rho"][1]
                .as_object_mut()
                .unwrap()
                .remove("l1");
        }),
        (&assessed, "a region's particles as text", &|v| {
            v["regions"]["fields"]["p"][0]["particles"] = json!("12")
        }),
        (&series, "a series without its orders", &|v| {
            v.as_object_mut().unwrap().remove("orders");
        }),
        (&series, "an order's verdict unknown", &|v| {
            v["orders"]["rho"]["converges"] = json!("yes")
        }),
        (&assessed, "an unknown cost as 0", &|v| {
            v["steps"] = json!(0)
        }),
        (&run, "a run's cost as null", &|v| {
            v["wall_seconds"] = Value::Null
        }),
        (&run, "a missing field", &|v| {
            v.as_object_mut().unwrap().remove("errors");
        }),
        (&run, "a misspelt field", &|v| {
            v["pair_interaction"] = json!(1)
        }),
        (&run, "steps as text", &|v| v["steps"] = json!("40")),
        (&run, "a norm's linf missing", &|v| {
            v["errors"]["rho"].as_object_mut().unwrap().remove("linf");
        }),
        (&assessed, "a source file's format unknown", &|v| {
            v["source"]["files"][0]["format"] = json!("xlsx")
        }),
        (&run, "another schema version", &|v| {
            v["schema_version"] = json!(2)
        }),
    ];
    for (base, what, edit) in cases {
        assert!(!wrong(base, edit).is_empty(), "{what} passed the schema");
    }
}
