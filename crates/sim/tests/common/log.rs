//! Reads an MCAP log back: every message decoded with the protobuf schema its channel names.
#![allow(dead_code)]

use std::collections::BTreeMap;

use prost_reflect::{DescriptorPool, DynamicMessage, Kind, ReflectMessage, Value};

/// One decoded message.
pub struct Decoded {
    /// The channel's topic.
    pub topic: String,
    /// The schema's name.
    pub schema: String,
    /// The message's log time (ns).
    pub log_time: u64,
    /// The message.
    pub msg: DynamicMessage,
}

/// Every message of the log, in the file's order, each decoded with its schema; panics
/// when a channel is not protobuf, a schema does not name a message of its descriptor set or
/// a message does not decode.
pub fn decode_log(bytes: &[u8]) -> Vec<Decoded> {
    let mut pools: BTreeMap<u16, DescriptorPool> = BTreeMap::new();
    let mut out = Vec::new();
    for m in mcap::MessageStream::new(bytes).unwrap() {
        let m = m.unwrap();
        assert_eq!(m.log_time, m.publish_time);
        assert_eq!(
            m.channel.message_encoding, "protobuf",
            "{}",
            m.channel.topic
        );
        let schema = m
            .channel
            .schema
            .as_ref()
            .expect("every channel has a schema");
        assert_eq!(schema.encoding, "protobuf", "{}", m.channel.topic);
        let pool = pools.entry(schema.id).or_insert_with(|| {
            DescriptorPool::decode(schema.data.as_ref()).expect("a file descriptor set")
        });
        let desc = pool
            .get_message_by_name(&schema.name)
            .unwrap_or_else(|| panic!("{}: no message {}", m.channel.topic, schema.name));
        let msg = DynamicMessage::decode(desc, m.data.as_ref())
            .unwrap_or_else(|e| panic!("{}: {e}", m.channel.topic));
        out.push(Decoded {
            topic: m.channel.topic.clone(),
            schema: schema.name.clone(),
            log_time: m.log_time,
            msg,
        });
    }
    out
}

/// The field at the dotted `path` (`g_b.position`), `None` where a message on the way is
/// absent.
pub fn field(msg: &DynamicMessage, path: &str) -> Option<Value> {
    let mut cur = msg.clone();
    let mut parts = path.split('.').peekable();
    while let Some(name) = parts.next() {
        let fd = cur
            .descriptor()
            .get_field_by_name(name)
            .unwrap_or_else(|| panic!("{}: no field {name}", cur.descriptor().full_name()));
        // An absent message field (an optional vehicle) is None; an absent scalar is its
        // default (proto3).
        let message = matches!(fd.kind(), Kind::Message(_)) && !fd.is_list();
        if message && !cur.has_field(&fd) {
            return None;
        }
        let v = cur.get_field(&fd).into_owned();
        if parts.peek().is_none() {
            return Some(v);
        }
        cur = match v {
            Value::Message(m) => m,
            other => panic!("{path}: {name} is {other:?}, not a message"),
        };
    }
    None
}

/// The number at `path`.
pub fn num(msg: &DynamicMessage, path: &str) -> f64 {
    match field(msg, path) {
        Some(Value::F64(x)) => x,
        other => panic!("{path}: {other:?} is not a double"),
    }
}

/// The boolean at `path`.
pub fn flag(msg: &DynamicMessage, path: &str) -> bool {
    match field(msg, path) {
        Some(Value::Bool(x)) => x,
        other => panic!("{path}: {other:?} is not a bool"),
    }
}

/// The string at `path`.
pub fn text(msg: &DynamicMessage, path: &str) -> String {
    match field(msg, path) {
        Some(Value::String(x)) => x,
        other => panic!("{path}: {other:?} is not a string"),
    }
}

/// The repeated doubles at `path`.
pub fn nums(msg: &DynamicMessage, path: &str) -> Vec<f64> {
    match field(msg, path) {
        Some(Value::List(l)) => l
            .iter()
            .map(|v| match v {
                Value::F64(x) => *x,
                other => panic!("{path}: {other:?} is not a double"),
            })
            .collect(),
        other => panic!("{path}: {other:?} is not a list"),
    }
}

/// The repeated messages at `path`.
pub fn list(msg: &DynamicMessage, path: &str) -> Vec<DynamicMessage> {
    match field(msg, path) {
        Some(Value::List(l)) => l
            .into_iter()
            .map(|v| match v {
                Value::Message(m) => m,
                other => panic!("{path}: {other:?} is not a message"),
            })
            .collect(),
        other => panic!("{path}: {other:?} is not a list"),
    }
}
