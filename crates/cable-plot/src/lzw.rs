//! GIF's LZW compression of 8-bit palette indices, quick on the animation's
//! frames: most of each changed rectangle is the transparent index.
//!
//! The output is greedy LZW with GIF's code-size steps and dictionary resets,
//! for `gif::Encoder::write_lzw_pre_encoded_frame` (the minimum code size 8,
//! then the codes): what weezl, behind `gif::Frame::make_lzw_pre_encoded`,
//! writes for the same indices, byte for byte, but for the few frames where
//! weezl misses a string its dictionary holds (its codes are then a little
//! longer; both decode to the same indices). The tests check both.
//!
//! Two things make it quicker. The dictionary is a small open-addressing hash
//! table (it stays in the cache; its entries are cleared one by one on a
//! reset). And a run of the transparent index `t` is matched in one step
//! instead of byte by byte: the strings `s`, `s t`, `s t t`, ... (`s` not
//! ending with `t`) are kept as a chain, the codes of `s` followed by 1, 2,
//! ... `t`, so that after `s` a run of `k` is the chain's `k`-th code, or its
//! last one.

/// Minimum code size: 8-bit indices.
const MIN_SIZE: u32 = 8;
const CLEAR: u16 = 1 << MIN_SIZE;
const END: u16 = CLEAR + 1;
const FIRST: u16 = CLEAR + 2;
const MAX_CODES: u16 = 4096;
const MAX_WIDTH: u32 = 12;
/// The hash table: twice as many slots as there can be codes.
const SLOT_BITS: u32 = 13;
const SLOTS: usize = 1 << SLOT_BITS;

/// A reusable encoder (its tables are allocated once).
pub struct Encoder {
    /// The strings of the dictionary that do not end with `run_byte`, by
    /// `(code << 8 | byte) + 1` (0: an empty slot): `keys[slot]` and the code
    /// of that string followed by that byte, `codes[slot]`.
    keys: Vec<u32>,
    codes: Vec<u16>,
    /// The slots that are set, to clear them on a reset.
    used: Vec<usize>,
    /// `chains[c]`, for a code `c` whose string does not end with `run_byte`
    /// (or is `run_byte` alone): the codes of that string followed by 1, 2,
    /// ... more `run_byte`, as far as the dictionary has them.
    chains: Vec<Vec<u16>>,
    run_byte: u8,
}

/// Bits on their way to the output, least significant first.
struct Bits<'a> {
    out: &'a mut Vec<u8>,
    buffer: u64,
    count: u32,
    width: u32,
}

impl Bits<'_> {
    fn put(&mut self, code: u16) {
        self.buffer |= u64::from(code) << self.count;
        self.count += self.width;
        while self.count >= 8 {
            self.out.push(self.buffer as u8);
            self.buffer >>= 8;
            self.count -= 8;
        }
    }

    fn finish(self) {
        if self.count > 0 {
            self.out.push(self.buffer as u8);
        }
    }
}

impl Encoder {
    /// An encoder that matches runs of `run_byte` quickly.
    pub fn new(run_byte: u8) -> Encoder {
        Encoder {
            keys: vec![0; SLOTS],
            codes: vec![0; SLOTS],
            used: Vec::with_capacity(usize::from(MAX_CODES)),
            chains: vec![Vec::new(); usize::from(MAX_CODES)],
            run_byte,
        }
    }

    /// The code of `current` followed by `byte`, or the slot for it.
    fn find(&self, current: u16, byte: u8) -> Result<u16, usize> {
        let key = (u32::from(current) << 8 | u32::from(byte)) + 1;
        let mut slot = (key.wrapping_mul(0x9e37_79b1) >> (32 - SLOT_BITS)) as usize;
        loop {
            match self.keys[slot] {
                k if k == key => return Ok(self.codes[slot]),
                0 => return Err(slot),
                _ => slot = (slot + 1) % SLOTS,
            }
        }
    }

    fn reset(&mut self, next: u16) {
        for &slot in &self.used {
            self.keys[slot] = 0;
        }
        self.used.clear();
        for chain in &mut self.chains[..usize::from(next.min(MAX_CODES))] {
            chain.clear();
        }
    }

    /// Appends the minimum code size and the LZW codes of `data` to `out`.
    pub fn encode(&mut self, data: &[u8], out: &mut Vec<u8>) {
        out.push(MIN_SIZE as u8);
        let mut bits = Bits {
            out,
            buffer: 0,
            count: 0,
            width: MIN_SIZE + 1,
        };
        bits.put(CLEAR);
        let Some((&first, rest)) = data.split_first() else {
            bits.put(END);
            bits.finish();
            return;
        };
        let t = self.run_byte;
        // The string matched so far: the `run`-th code of the chain of
        // `base` (`base` itself for 0).
        let (mut base, mut run) = (u16::from(first), 0);
        let code = |chains: &[Vec<u16>], base: u16, run: usize| {
            if run == 0 {
                base
            } else {
                chains[usize::from(base)][run - 1]
            }
        };
        // The next code to assign, and where it goes in the table.
        let mut next = FIRST;
        let mut slot = 0;
        let mut i = 0;
        while i < rest.len() {
            let byte = rest[i];
            let current = code(&self.chains, base, run);
            if byte == t {
                // As many `t` as the input has and the chain goes.
                let longest = self.chains[usize::from(base)].len();
                if run < longest {
                    let ahead = run_length(&rest[i..], t, longest - run);
                    run += ahead;
                    i += ahead;
                    continue;
                }
            } else {
                match self.find(current, byte) {
                    Ok(found) => {
                        (base, run) = (found, 0);
                        i += 1;
                        continue;
                    }
                    Err(empty) => slot = empty,
                }
            }
            // `current` followed by `byte` is not in the dictionary.
            bits.put(current);
            if next < MAX_CODES {
                if byte == t {
                    self.chains[usize::from(base)].push(next);
                } else {
                    self.keys[slot] = (u32::from(current) << 8 | u32::from(byte)) + 1;
                    self.codes[slot] = next;
                    self.used.push(slot);
                }
            }
            next += 1;
            if u32::from(next) > 1 << bits.width && bits.width < MAX_WIDTH {
                bits.width += 1;
            }
            if next > MAX_CODES {
                bits.put(CLEAR);
                self.reset(next);
                next = FIRST;
                bits.width = MIN_SIZE + 1;
            }
            (base, run) = (u16::from(byte), 0);
            i += 1;
        }
        bits.put(code(&self.chains, base, run));
        // The decoder adds an entry on reading that code, and may widen.
        if u32::from(next) >= 1 << bits.width && bits.width < MAX_WIDTH {
            bits.width += 1;
        }
        bits.put(END);
        bits.finish();
        self.reset(next);
    }
}

/// How many of the first `limit` bytes of `data` are `t` before another byte.
fn run_length(data: &[u8], t: u8, limit: usize) -> usize {
    let data = &data[..limit.min(data.len())];
    let word = u64::from_ne_bytes([t; 8]);
    let words = |chunk: &[u8]| {
        chunk
            .chunks_exact(8)
            .map(|w| u64::from_ne_bytes(w.try_into().expect("8 bytes")) ^ word)
            .fold(0, |d, x| d | x)
    };
    // 32 bytes at a time, then 8, then one by one.
    let mut n = 0;
    for chunk in data.chunks_exact(32) {
        if words(chunk) != 0 {
            break;
        }
        n += 32;
    }
    for chunk in data[n..].chunks_exact(8) {
        if words(chunk) != 0 {
            break;
        }
        n += 8;
    }
    n + data[n..].iter().take_while(|&&b| b == t).count()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What `gif` (weezl) writes for `data`.
    fn reference(data: &[u8]) -> Vec<u8> {
        let mut frame = gif::Frame {
            width: data.len() as u16,
            height: 1,
            buffer: std::borrow::Cow::Borrowed(data),
            ..gif::Frame::default()
        };
        frame.make_lzw_pre_encoded();
        frame.buffer.into_owned()
    }

    fn ours(encoder: &mut Encoder, data: &[u8]) -> Vec<u8> {
        let mut out = Vec::new();
        encoder.encode(data, &mut out);
        out
    }

    /// A small deterministic generator.
    fn noise(seed: &mut u64) -> u64 {
        *seed ^= *seed << 13;
        *seed ^= *seed >> 7;
        *seed ^= *seed << 17;
        *seed
    }

    /// `encoded` decoded again, through a one-frame GIF of `len` pixels.
    fn decode(encoded: &[u8], len: usize) -> Vec<u8> {
        let mut file = Vec::new();
        let mut gif = gif::Encoder::new(&mut file, len as u16, 1, &[0; 768]).unwrap();
        let frame = gif::Frame {
            width: len as u16,
            height: 1,
            buffer: std::borrow::Cow::Borrowed(encoded),
            ..gif::Frame::default()
        };
        gif.write_lzw_pre_encoded_frame(&frame).unwrap();
        drop(gif);
        let mut options = gif::DecodeOptions::new();
        options.set_color_output(gif::ColorOutput::Indexed);
        let mut decoder = options.read_info(&file[..]).unwrap();
        let frame = decoder.read_next_frame().unwrap().expect("a frame");
        frame.buffer.to_vec()
    }

    #[test]
    fn decodes_to_its_input_and_is_what_weezl_writes_for_runs() {
        let mut encoder = Encoder::new(255);
        let mut seed = 0x9e37_79b9_7f4a_7c15;
        let mut cases: Vec<Vec<u8>> = vec![
            vec![255],
            vec![255; 2],
            vec![255; 3],
            vec![7, 255],
            vec![255; 60_000],
            (0..=255).collect(),
        ];
        // Transparent runs of every length with a few colours between, as in
        // a frame's changed rectangle, long enough for several resets.
        for colours in [2u64, 6, 40, 255] {
            let mut data = vec![255u8];
            while data.len() < 60_000 {
                let run = (noise(&mut seed) % 700) as usize;
                data.extend(std::iter::repeat_n(255, run));
                for _ in 0..noise(&mut seed) % 4 {
                    data.push((noise(&mut seed) % colours) as u8);
                }
            }
            data.truncate(60_000);
            cases.push(data);
        }
        for (k, data) in cases.iter().enumerate() {
            // The encoder is reused, as for the frames of a GIF.
            let encoded = ours(&mut encoder, data);
            assert_eq!(decode(&encoded, data.len()), *data, "case {k}");
            assert_eq!(encoded, reference(data), "case {k}");
        }
        // Noise fills the dictionary every ~4000 bytes. weezl sometimes
        // misses a string its dictionary has (it then stores it twice), so
        // the codes differ from here on; both decode to the input, and ours
        // is no longer.
        let mut data: Vec<u8> = (0..60_000).map(|_| noise(&mut seed) as u8).collect();
        data.push(255);
        let encoded = ours(&mut encoder, &data);
        assert_eq!(decode(&encoded, data.len()), data, "noise");
        assert!(encoded.len() <= reference(&data).len());
    }

    #[test]
    fn an_empty_input_is_a_clear_and_an_end() {
        let mut encoder = Encoder::new(255);
        // 256 and 257 in 9 bits each: 18 bits, 3 bytes.
        assert_eq!(ours(&mut encoder, &[]), vec![8, 0x00, 0x03, 0x02]);
    }

    #[test]
    fn run_length_stops_at_the_first_other_byte_or_the_limit() {
        for len in [0, 1, 7, 8, 9, 31, 32, 33, 40, 64, 100] {
            for stop in 0..=len {
                let mut data = vec![9u8; len];
                if stop < len {
                    data[stop] = 1;
                }
                assert_eq!(run_length(&data, 9, 1000), stop, "{len} {stop}");
                assert_eq!(run_length(&data, 9, 20), stop.min(20), "{len} {stop}");
            }
        }
        let mut data = vec![9u8; 40];
        data[21] = 1;
        assert_eq!(run_length(&data, 9, 100), 21);
        assert_eq!(run_length(&data, 9, 5), 5);
        assert_eq!(run_length(&data, 9, 21), 21);
        assert_eq!(run_length(&data[22..], 9, 100), 18);
        assert_eq!(run_length(&data, 1, 100), 0);
    }
}
