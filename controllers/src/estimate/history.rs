//! A fixed-size ring of the last [`HISTORY`] samples, newest first: what the EKF keeps to
//! fuse a late measurement at the sample it was taken and re-propagate to the present.

/// How many samples back a late measurement can reach (its age in control periods, at most
/// `HISTORY - 1`): 127 ms at 1 kHz, 1.27 s at 100 Hz.
pub const HISTORY: usize = 128;

/// The last [`HISTORY`] values pushed; no allocation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ring<T> {
    items: [T; HISTORY],
    /// Where the newest is.
    head: usize,
    /// How many are held, up to [`HISTORY`].
    len: usize,
}

impl<T: Copy + Default> Ring<T> {
    /// An empty ring.
    pub fn new() -> Self {
        Self {
            items: [T::default(); HISTORY],
            head: 0,
            len: 0,
        }
    }

    /// How many values it holds.
    #[inline]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Adds `item` as the newest, forgetting the oldest when full.
    #[inline]
    pub fn push(&mut self, item: T) {
        self.head = (self.head + 1) % HISTORY;
        self.items[self.head] = item;
        self.len = (self.len + 1).min(HISTORY);
    }

    /// The value pushed `back` pushes ago (0: the newest), if still held.
    #[inline]
    pub fn back(&mut self, back: usize) -> Option<&mut T> {
        (back < self.len).then(|| &mut self.items[(self.head + HISTORY - back) % HISTORY])
    }

    /// Forgets every value.
    pub fn clear(&mut self) {
        self.len = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn holds_the_last_history_values_newest_first() {
        let mut r = Ring::<u32>::new();
        assert!(r.back(0).is_none());
        for i in 0..(HISTORY as u32 + 10) {
            r.push(i);
        }
        assert_eq!(r.len(), HISTORY);
        let newest = HISTORY as u32 + 9;
        assert_eq!(*r.back(0).unwrap(), newest);
        assert_eq!(*r.back(HISTORY - 1).unwrap(), newest - (HISTORY as u32 - 1));
        assert!(r.back(HISTORY).is_none());
        r.clear();
        assert_eq!(r.len(), 0);
    }
}
