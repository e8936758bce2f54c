"""1 - exp(-a) and exp(-a) in arithmetic that LLVM vectorises (1 - exp(-a) also in float32).

The regularised Biot-Savart kernel needs 1 - exp(-r^2 / 2 sigma^2) for every pair;
`math.exp` is a library call that stops LLVM from vectorising the loop around it,
these polynomials are not.
"""

from __future__ import annotations

import math

import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.extending import intrinsic, overload

# Cody-Waite split of ln 2 and the Taylor coefficients of -expm1(-r) = r - r^2/2! + ...
LN2_HI = 6.93147180369123816490e-01
LN2_LO = 1.90821492927058770002e-10
INV_LN2 = 1.44269504088896338700e+00
_C = [-((-1.0) ** n) / math.factorial(n) for n in range(1, 14)]
C1, C2, C3, C4, C5, C6, C7, C8, C9, C10, C11, C12, C13 = _C


@intrinsic
def _as_float64(typingctx, bits):
    """Reinterpret the bits of an int64 as a float64 (an LLVM bitcast, which vectorises)."""
    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.DoubleType())

    return types.float64(types.int64), codegen


@njit(inline="always", cache=True)
def _reduced(a):
    """(2^-k, 1 - e^-r) with a = k ln 2 + r, |r| <= ln 2 / 2: 1 - e^-r by its Taylor
    polynomial to r^13 (no cancellation as r -> 0), 2^-k built from its exponent bits."""
    k = math.floor(a * INV_LN2 + 0.5)
    r = (a - k * LN2_HI) - k * LN2_LO
    q = C13
    q = q * r + C12
    q = q * r + C11
    q = q * r + C10
    q = q * r + C9
    q = q * r + C8
    q = q * r + C7
    q = q * r + C6
    q = q * r + C5
    q = q * r + C4
    q = q * r + C3
    q = q * r + C2
    q = q * r + C1
    q = q * r
    return _as_float64((1023 - np.int64(k)) << 52), q


@njit(inline="always", cache=True)
def one_minus_exp(a):
    """1 - exp(-a) for a >= 0, to a few ulp, in arithmetic that LLVM vectorises:
    1 - exp(-a) = (1 - 2^-k) + 2^-k (1 - e^-r) (`_reduced`). a is clamped at 40, where
    exp(-a) < 5e-18."""
    p, q = _reduced(min(a, 40.0))
    return (1.0 - p) + p * q


@intrinsic
def _as_float32(typingctx, bits):
    """Reinterpret the bits of an int32 as a float32."""
    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.FloatType())

    return types.float32(types.int32), codegen


_C32 = [np.float32(c) for c in _C[:8]]
F1, F2, F3, F4, F5, F6, F7, F8 = _C32
F_INV_LN2 = np.float32(INV_LN2)
F_LN2 = np.float32(math.log(2.0))


@njit(inline="always", cache=True)
def one_minus_exp32(a):
    """1 - exp(-a) in float32 arithmetic: the same reduction, Taylor to r^8, a <= 20."""
    a = min(a, np.float32(20.0))
    k = np.float32(math.floor(a * F_INV_LN2 + np.float32(0.5)))
    r = a - k * F_LN2
    q = F8
    q = q * r + F7
    q = q * r + F6
    q = q * r + F5
    q = q * r + F4
    q = q * r + F3
    q = q * r + F2
    q = q * r + F1
    q = q * r
    p = _as_float32((np.int32(127) - np.int32(k)) << np.int32(23))
    return (np.float32(1.0) - p) + p * q


def one_minus_exp_of(a):
    """1 - exp(-a) in the precision of a: `one_minus_exp` or `one_minus_exp32`."""
    return -math.expm1(-a)


@overload(one_minus_exp_of, inline="always")
def _one_minus_exp_of(a):
    if a == types.float32:
        return lambda a: one_minus_exp32(a)
    return lambda a: one_minus_exp(a)


@njit(inline="always", cache=True)
def exp_neg(a):
    """exp(-a) for a >= 0, to a few ulp, in arithmetic that LLVM vectorises:
    exp(-a) = 2^-k (1 - (1 - e^-r)) (`_reduced`); a is clamped at 700."""
    p, q = _reduced(min(a, 700.0))
    return p * (1.0 - q)
