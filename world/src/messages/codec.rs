//! The one encode/decode pair for every message that crosses a transport.
//! bincode 2 (serde mode, standard config) today; swapping the codec means
//! changing this file only.

use serde::{Serialize, de::DeserializeOwned};

/// Why bytes could not be decoded into a message.
#[derive(Debug, thiserror::Error)]
pub enum DecodeError {
    /// The bytes are not a valid encoding of the expected type.
    #[error("malformed message: {0}")]
    Malformed(String),
    /// A valid message was followed by bytes that belong to nothing.
    #[error("{extra} trailing bytes after a {used}-byte message")]
    TrailingBytes { used: usize, extra: usize },
}

fn config() -> bincode::config::Configuration {
    bincode::config::standard()
}

/// Encodes a message.
pub fn encode<T: Serialize>(msg: &T) -> Vec<u8> {
    bincode::serde::encode_to_vec(msg, config()).expect("messages always encode")
}

/// The length of [`encode`]'s bytes, without making them.
pub fn encoded_len<T: Serialize>(msg: &T) -> usize {
    let mut w = bincode::enc::write::SizeWriter::default();
    bincode::serde::encode_into_writer(msg, &mut w, config()).expect("messages always encode");
    w.bytes_written
}

/// Decodes a message, rejecting trailing bytes.
pub fn decode<T: DeserializeOwned>(bytes: &[u8]) -> Result<T, DecodeError> {
    let (msg, used) = bincode::serde::decode_from_slice(bytes, config())
        .map_err(|e| DecodeError::Malformed(e.to_string()))?;
    if used != bytes.len() {
        return Err(DecodeError::TrailingBytes {
            used,
            extra: bytes.len() - used,
        });
    }
    Ok(msg)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Point, Pose};
    use crate::messages::{Command, Gossip, PeerUpdate, Record, Stale, View, ViewId};

    #[test]
    fn round_trip_and_trailing_bytes() {
        let p = PeerUpdate {
            t: 12,
            from: 3,
            pose: Pose {
                pos: Point::new(0.5, 0.25),
                heading: 1.0,
            },
            seen: vec![1, 2, 99],
            passed: vec![7],
            plan_hash: 0xDEAD_BEEF,
            view: ViewId { epoch: 3, hash: 9 },
            full_view: Some(View {
                epoch: 3,
                at: 10,
                members: vec![1, 3],
                poses: vec![Pose::default(); 2],
            }),
            gossip: Gossip {
                stale: vec![Stale {
                    uav: 1,
                    age: 4,
                    gaps: 0b101,
                    hops: 2,
                }],
                records: vec![Record {
                    origin: 1,
                    back: 2,
                    pose: Pose::default(),
                    seen: vec![5],
                    passed: vec![],
                }],
            },
        };
        let mut bytes = encode(&p);
        assert_eq!(encoded_len(&p), bytes.len());
        assert_eq!(decode::<PeerUpdate>(&bytes).unwrap(), p);
        bytes.push(0);
        assert!(matches!(
            decode::<PeerUpdate>(&bytes),
            Err(DecodeError::TrailingBytes { extra: 1, .. })
        ));
        assert!(decode::<Command>(&bytes[..3]).is_err());
    }
}
