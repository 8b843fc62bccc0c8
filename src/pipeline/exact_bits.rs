//! Exact, NaN-safe text for floating-point data in JSON records: a number as the 64 bits of its
//! IEEE-754 form (a JSON integer, which every parser keeps exactly), an array of numbers as
//! the base64 of their little-endian bytes.

/// The bits of `x`.
pub fn scalar(x: f64) -> u64 {
    x.to_bits()
}

/// The number of `bits`.
pub fn from_scalar(bits: u64) -> f64 {
    f64::from_bits(bits)
}

const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/// `values` as base64 (RFC 4648, with padding) of their little-endian bytes.
pub fn array(values: &[f64]) -> String {
    let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(ALPHABET[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// The numbers of a base64 text made by [`array`]; an error says what is wrong.
pub fn from_array(text: &str) -> Result<Vec<f64>, String> {
    let digit = |c: u8| -> Result<u32, String> {
        ALPHABET
            .iter()
            .position(|&a| a == c)
            .map(|p| p as u32)
            .ok_or_else(|| format!("'{}' is not a base64 digit", c as char))
    };
    let text = text.as_bytes();
    if !text.len().is_multiple_of(4) {
        return Err(format!(
            "base64 of {} characters, not a multiple of 4",
            text.len()
        ));
    }
    let mut bytes = Vec::with_capacity(text.len() / 4 * 3);
    for quad in text.chunks(4) {
        let pad = quad.iter().rev().take_while(|&&c| c == b'=').count();
        if pad > 2 {
            return Err("more than two '=' in a group".into());
        }
        let mut n = 0u32;
        for &c in &quad[..4 - pad] {
            n = (n << 6) | digit(c)?;
        }
        n <<= 6 * pad as u32;
        let group = [(n >> 16) as u8, (n >> 8) as u8, n as u8];
        bytes.extend_from_slice(&group[..3 - pad]);
    }
    if !bytes.len().is_multiple_of(8) {
        return Err(format!("{} bytes, not whole 8-byte numbers", bytes.len()));
    }
    Ok(bytes
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_rfc_4648() {
        // RFC 4648's test vectors, through the byte encoder behind `array`
        let one = f64::from_le_bytes(*b"foobar\0\0");
        assert_eq!(array(&[one]), "Zm9vYmFyAAA=");
        assert_eq!(array(&[]), "");
    }

    #[test]
    fn every_bit_survives_the_round_trip() {
        let values = [
            0.0,
            -0.0,
            1.0 / 3.0,
            f64::MIN_POSITIVE / 2.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::from_bits(0x7ff8_0000_dead_beef),
        ];
        for n in 0..values.len() {
            let back = from_array(&array(&values[..n])).unwrap();
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&back), bits(&values[..n]));
        }
        assert_eq!(from_scalar(scalar(-0.0)).to_bits(), (-0.0f64).to_bits());
    }

    #[test]
    fn bad_text_is_an_error() {
        assert!(from_array("Zm9").is_err());
        assert!(from_array("Zm9v").is_err()); // 3 bytes, not a whole number
        assert!(from_array("Zm9*").is_err());
    }
}
