//! Two f64 lanes: the 128-bit vectors of wasm32 (`simd128`, which the wasm build enables) and
//! x86_64 (SSE2, always there), a plain pair elsewhere. The small complex systems of the sweep
//! engine (n of about 10) keep their matrices as separate real and imaginary columns; a column
//! is a few rows long, so a loop left to the compiler's vectorizer runs mostly in its scalar
//! remainder, while these pairs run every two rows as one vector operation.

#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
mod imp {
    use core::arch::wasm32::*;

    /// Two f64 lanes.
    #[derive(Clone, Copy)]
    pub struct F2(v128);

    impl F2 {
        /// Both lanes `x`.
        #[inline(always)]
        pub fn splat(x: f64) -> F2 {
            F2(f64x2_splat(x))
        }
        /// Two f64 at `p`.
        ///
        /// # Safety
        /// `p` and `p + 1` are valid for reads.
        #[inline(always)]
        pub unsafe fn read(p: *const f64) -> F2 {
            F2(unsafe { v128_load(p as *const v128) })
        }
        /// Into `p` and `p + 1`.
        ///
        /// # Safety
        /// `p` and `p + 1` are valid for writes.
        #[inline(always)]
        pub unsafe fn write(self, p: *mut f64) {
            unsafe { v128_store(p as *mut v128, self.0) }
        }
        #[inline(always)]
        pub fn add(self, o: F2) -> F2 {
            F2(f64x2_add(self.0, o.0))
        }
        #[inline(always)]
        pub fn sub(self, o: F2) -> F2 {
            F2(f64x2_sub(self.0, o.0))
        }
        #[inline(always)]
        pub fn mul(self, o: F2) -> F2 {
            F2(f64x2_mul(self.0, o.0))
        }
        #[inline(always)]
        pub fn div(self, o: F2) -> F2 {
            F2(f64x2_div(self.0, o.0))
        }
        #[inline(always)]
        pub fn abs(self) -> F2 {
            F2(f64x2_abs(self.0))
        }
        /// The sum of the two lanes.
        #[inline(always)]
        pub fn total(self) -> f64 {
            f64x2_extract_lane::<0>(self.0) + f64x2_extract_lane::<1>(self.0)
        }
    }
}

#[cfg(all(target_arch = "x86_64", not(all(target_arch = "wasm32", target_feature = "simd128"))))]
mod imp {
    use core::arch::x86_64::*;

    /// Two f64 lanes.
    #[derive(Clone, Copy)]
    pub struct F2(__m128d);

    impl F2 {
        /// Both lanes `x`.
        #[inline(always)]
        pub fn splat(x: f64) -> F2 {
            // SAFETY: SSE2 is part of x86_64
            F2(unsafe { _mm_set1_pd(x) })
        }
        /// Two f64 at `p`.
        ///
        /// # Safety
        /// `p` and `p + 1` are valid for reads.
        #[inline(always)]
        pub unsafe fn read(p: *const f64) -> F2 {
            F2(unsafe { _mm_loadu_pd(p) })
        }
        /// Into `p` and `p + 1`.
        ///
        /// # Safety
        /// `p` and `p + 1` are valid for writes.
        #[inline(always)]
        pub unsafe fn write(self, p: *mut f64) {
            unsafe { _mm_storeu_pd(p, self.0) }
        }
        #[inline(always)]
        pub fn add(self, o: F2) -> F2 {
            // SAFETY: SSE2
            F2(unsafe { _mm_add_pd(self.0, o.0) })
        }
        #[inline(always)]
        pub fn sub(self, o: F2) -> F2 {
            // SAFETY: SSE2
            F2(unsafe { _mm_sub_pd(self.0, o.0) })
        }
        #[inline(always)]
        pub fn mul(self, o: F2) -> F2 {
            // SAFETY: SSE2
            F2(unsafe { _mm_mul_pd(self.0, o.0) })
        }
        #[inline(always)]
        pub fn div(self, o: F2) -> F2 {
            // SAFETY: SSE2
            F2(unsafe { _mm_div_pd(self.0, o.0) })
        }
        #[inline(always)]
        pub fn abs(self) -> F2 {
            // SAFETY: SSE2 (the sign bit cleared)
            F2(unsafe { _mm_andnot_pd(_mm_set1_pd(-0.0), self.0) })
        }
        /// The sum of the two lanes.
        #[inline(always)]
        pub fn total(self) -> f64 {
            let mut a = [0.0; 2];
            // SAFETY: SSE2, two f64 of `a`
            unsafe { _mm_storeu_pd(a.as_mut_ptr(), self.0) };
            a[0] + a[1]
        }
    }
}

#[cfg(not(any(target_arch = "x86_64", all(target_arch = "wasm32", target_feature = "simd128"))))]
mod imp {
    /// Two f64 lanes.
    #[derive(Clone, Copy)]
    pub struct F2([f64; 2]);

    impl F2 {
        /// Both lanes `x`.
        #[inline(always)]
        pub fn splat(x: f64) -> F2 {
            F2([x, x])
        }
        /// Two f64 at `p`.
        ///
        /// # Safety
        /// `p` and `p + 1` are valid for reads.
        #[inline(always)]
        pub unsafe fn read(p: *const f64) -> F2 {
            unsafe { F2([*p, *p.add(1)]) }
        }
        /// Into `p` and `p + 1`.
        ///
        /// # Safety
        /// `p` and `p + 1` are valid for writes.
        #[inline(always)]
        pub unsafe fn write(self, p: *mut f64) {
            unsafe {
                *p = self.0[0];
                *p.add(1) = self.0[1];
            }
        }
        #[inline(always)]
        pub fn add(self, o: F2) -> F2 {
            F2([self.0[0] + o.0[0], self.0[1] + o.0[1]])
        }
        #[inline(always)]
        pub fn sub(self, o: F2) -> F2 {
            F2([self.0[0] - o.0[0], self.0[1] - o.0[1]])
        }
        #[inline(always)]
        pub fn mul(self, o: F2) -> F2 {
            F2([self.0[0] * o.0[0], self.0[1] * o.0[1]])
        }
        #[inline(always)]
        pub fn div(self, o: F2) -> F2 {
            F2([self.0[0] / o.0[0], self.0[1] / o.0[1]])
        }
        #[inline(always)]
        pub fn abs(self) -> F2 {
            F2([self.0[0].abs(), self.0[1].abs()])
        }
        /// The sum of the two lanes.
        #[inline(always)]
        pub fn total(self) -> f64 {
            self.0[0] + self.0[1]
        }
    }
}

pub(crate) use imp::F2;

/// A complex number in two lanes each: (re, im) of two rows.
#[derive(Clone, Copy)]
pub(crate) struct C2 {
    pub re: F2,
    pub im: F2,
}

impl C2 {
    /// Both rows `(re, im)`.
    #[inline(always)]
    pub fn splat(re: f64, im: f64) -> C2 {
        C2 { re: F2::splat(re), im: F2::splat(im) }
    }
    /// Two rows at `re`, `im`.
    ///
    /// # Safety
    /// `re`, `re + 1`, `im`, `im + 1` are valid for reads.
    #[inline(always)]
    pub unsafe fn read(re: *const f64, im: *const f64) -> C2 {
        unsafe { C2 { re: F2::read(re), im: F2::read(im) } }
    }
    /// Into two rows at `re`, `im`.
    ///
    /// # Safety
    /// `re`, `re + 1`, `im`, `im + 1` are valid for writes.
    #[inline(always)]
    pub unsafe fn write(self, re: *mut f64, im: *mut f64) {
        unsafe {
            self.re.write(re);
            self.im.write(im);
        }
    }
    #[inline(always)]
    pub fn add(self, o: C2) -> C2 {
        C2 { re: self.re.add(o.re), im: self.im.add(o.im) }
    }
    #[inline(always)]
    pub fn sub(self, o: C2) -> C2 {
        C2 { re: self.re.sub(o.re), im: self.im.sub(o.im) }
    }
    #[inline(always)]
    pub fn mul(self, o: C2) -> C2 {
        C2 { re: self.re.mul(o.re).sub(self.im.mul(o.im)), im: self.re.mul(o.im).add(self.im.mul(o.re)) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The lanes compute what scalar complex arithmetic computes.
    #[test]
    fn lanes_match_scalar_complex() {
        use num_complex::Complex64 as C;
        let a = [C::new(1.5, -2.0), C::new(-0.25, 3.0)];
        let b = [C::new(0.5, 4.0), C::new(2.0, -1.0)];
        let (ar, ai): (Vec<f64>, Vec<f64>) = a.iter().map(|z| (z.re, z.im)).unzip();
        let (br, bi): (Vec<f64>, Vec<f64>) = b.iter().map(|z| (z.re, z.im)).unzip();
        // SAFETY: two values each
        let (x, y) = unsafe { (C2::read(ar.as_ptr(), ai.as_ptr()), C2::read(br.as_ptr(), bi.as_ptr())) };
        for (r, want) in [(x.mul(y), [a[0] * b[0], a[1] * b[1]]), (x.add(y), [a[0] + b[0], a[1] + b[1]]), (x.sub(y), [a[0] - b[0], a[1] - b[1]])] {
            let (mut re, mut im) = ([0.0; 2], [0.0; 2]);
            // SAFETY: two places each
            unsafe { r.write(re.as_mut_ptr(), im.as_mut_ptr()) };
            for l in 0..2 {
                assert_eq!(C::new(re[l], im[l]), want[l]);
            }
        }
        let mut s = [0.0; 2];
        // SAFETY: two places
        unsafe { F2::splat(7.0).write(s.as_mut_ptr()) };
        assert_eq!(s, [7.0, 7.0]);
    }
}
