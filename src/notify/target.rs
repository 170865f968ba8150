//! The `notify` member of a study document: where its events go. It is the service's, not
//! the physics': the API takes it off the document before the study is read, so that the
//! simulator's strict reader (which refuses unknown keys) never sees a URL.

use serde_json::Value;

use crate::sim::{InputError, InputKind};
use crate::store::webhooks::EVENT_TYPES;

/// The events sent when the document names none: the study's end, however it ends.
pub const DEFAULT_EVENTS: [&str; 3] = ["study.succeeded", "study.failed", "study.cancelled"];

/// A `notify` as written, its URL not yet checked as a destination.
#[derive(Clone, Debug, PartialEq)]
pub struct Notify {
    pub url: String,
    pub events: Vec<String>,
}

/// Read `notify`; an error names its field (`notify.url`, `notify.events[1]`).
pub fn parse(value: &Value) -> Result<Notify, InputError> {
    let Some(object) = value.as_object() else {
        return Err(InputError::new(
            "notify",
            "must be an object: {\"url\": …, \"events\": […]}",
        ));
    };
    if let Some(key) = object
        .keys()
        .find(|k| !matches!(k.as_str(), "url" | "events"))
    {
        return Err(InputError::new(
            format!("notify.{key}"),
            "unknown key; notify has url and events",
        )
        .of_kind(InputKind::UnknownField));
    }
    let url = match object.get("url") {
        Some(Value::String(url)) => url.clone(),
        Some(_) => return Err(InputError::new("notify.url", "must be a string")),
        None => return Err(InputError::new("notify.url", "is required")),
    };
    let events = match object.get("events") {
        None | Some(Value::Null) => DEFAULT_EVENTS.map(String::from).to_vec(),
        Some(Value::Array(items)) => events(items)?,
        Some(_) => {
            return Err(InputError::new(
                "notify.events",
                "must be an array of event types",
            ));
        }
    };
    Ok(Notify { url, events })
}

fn events(items: &[Value]) -> Result<Vec<String>, InputError> {
    if items.is_empty() {
        return Err(InputError::new(
            "notify.events",
            "names no event; leave it out for the study's end",
        ));
    }
    let mut out: Vec<String> = Vec::new();
    for (i, item) in items.iter().enumerate() {
        let field = format!("notify.events[{i}]");
        let known = item.as_str().filter(|e| EVENT_TYPES.contains(e));
        let Some(event) = known else {
            let reason = format!("must be one of {}", EVENT_TYPES.join(", "));
            return Err(InputError::new(field, reason));
        };
        if out.iter().any(|e| e == event) {
            return Err(InputError::new(field, "names an event twice"));
        }
        out.push(event.to_string());
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use serde_json::json;

    use super::*;

    fn field(value: Value) -> String {
        parse(&value).unwrap_err().field
    }

    #[test]
    fn every_field_is_checked_by_name() {
        assert_eq!(field(json!("https://a.test")), "notify");
        assert_eq!(field(json!({})), "notify.url");
        assert_eq!(field(json!({"url": 3})), "notify.url");
        assert_eq!(
            field(json!({"url": "https://a.test", "secret": "x"})),
            "notify.secret"
        );
        assert_eq!(
            field(json!({"url": "https://a.test", "events": "study.failed"})),
            "notify.events"
        );
        assert_eq!(
            field(json!({"url": "https://a.test", "events": []})),
            "notify.events"
        );
        let events = json!({"url": "https://a.test", "events": ["study.failed", "study.done"]});
        assert_eq!(field(events), "notify.events[1]");
        let twice = json!({"url": "https://a.test", "events": ["study.failed", "study.failed"]});
        assert_eq!(field(twice), "notify.events[1]");
    }

    #[test]
    fn the_events_default_to_the_end() {
        let notify = parse(&json!({"url": "https://a.test/h"})).unwrap();
        assert_eq!(notify.events, DEFAULT_EVENTS);
        let progress = json!({"url": "https://a.test/h", "events": ["study.progress"]});
        assert_eq!(parse(&progress).unwrap().events, ["study.progress"]);
    }
}
