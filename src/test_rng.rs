//! The tests' pseudo-random numbers: Marsaglia's xorshift64, so that a
//! randomized test draws the same cases on every run and machine.

pub struct XorShift(pub u64);

impl XorShift {
    pub fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }

    /// A number in `0..range`.
    pub fn below(&mut self, range: i32) -> i32 {
        (self.next_u64() % range as u64) as i32
    }
}
