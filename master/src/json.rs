//! JSON helpers of the result documents (metrics.json, the provenance
//! block): name-value pairs serialized as one object, in their order.

use serde::ser::{Serialize, SerializeMap, Serializer};

/// `serialize_with` of a field of (name, value) pairs: a JSON object in their order.
pub fn ordered<S: Serializer, V: Serialize>(v: &[(String, V)], s: S) -> Result<S::Ok, S::Error> {
    Ordered(v).serialize(s)
}

/// Pairs serialized as a JSON object in their order.
pub struct Ordered<'a, V>(pub &'a [(String, V)]);

impl<V: Serialize> Serialize for Ordered<'_, V> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}
