//! The identity of a study (SHA-256 of the tool version, the study file
//! and the base problem) and the checksum of a progress record's lines.

use optimizer::problem::sha256_hex;

/// SHA-256, in hex, of the tool version, the study file's text and the
/// base problem's text, each preceded by its length so that no two
/// different inputs are hashed as the same bytes. A result depends on
/// nothing else, so equal hashes mean equal rows.
pub(crate) fn study_hash(study_text: &str, base_text: &str) -> String {
    let mut bytes = b"slungwheel study\0".to_vec();
    for part in [env!("CARGO_PKG_VERSION"), study_text, base_text] {
        bytes.extend_from_slice(&(part.len() as u64).to_le_bytes());
        bytes.extend_from_slice(part.as_bytes());
    }
    sha256_hex(&bytes)
}

/// 64-bit FNV-1a of `bytes`: enough to tell a line torn by a crash from a
/// whole one (not a defence against tampering).
pub(crate) fn checksum(bytes: &[u8]) -> u64 {
    const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0100_0000_01b3;
    bytes.iter().fold(OFFSET, |hash, &byte| {
        (hash ^ u64::from(byte)).wrapping_mul(PRIME)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_of_known_strings() {
        // Published FNV-1a 64 test vectors.
        assert_eq!(checksum(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(checksum(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(checksum(b"foobar"), 0x8594_4171_f739_67e8);
    }

    #[test]
    fn the_hash_separates_the_two_files() {
        let whole = study_hash("ab", "c");
        assert_eq!(whole.len(), 64);
        assert_ne!(whole, study_hash("a", "bc"));
        assert_eq!(whole, study_hash("ab", "c"));
    }
}
