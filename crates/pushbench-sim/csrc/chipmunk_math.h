/*
 * Exact shortcuts for the libm calls Chipmunk makes on every `cpSpaceStep`, included first in
 * the one translation unit that build.rs compiles Chipmunk's stepping files as.
 *
 * Chipmunk reaches libm only through its `cpf*` macros (chipmunk_types.h). Every substep it
 * evaluates `pow(collisionBias, dt)` and `pow(damping, dt)` (the same arguments each time:
 * gym_pusht's bias and `damping = 0`) and, for every body, `cos(a)` and `sin(a)` of its angle
 * (0 for the pusher; the block's, unchanged while it rests). The functions below return what
 * libm returns, bit for bit:
 *   - `pow(+0, y)` is +0 for every y > 0 and `cos(+0)`, `sin(+0)` are 1 and +0: C99 Annex F
 *     fixes these values, so libm is not called for them;
 *   - otherwise the last argument and result are remembered per thread (libm's functions are
 *     pure: the same argument bits give the same result), so a repeated argument costs a
 *     comparison instead of the evaluation.
 * Nothing else changes: the remaining calls go to the same libm functions with the same
 * arguments.
 */
#ifndef PUSHBENCH_CHIPMUNK_MATH_H
#define PUSHBENCH_CHIPMUNK_MATH_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "chipmunk/chipmunk_types.h"

#if !CP_USE_DOUBLES
#error "pushbench builds Chipmunk with doubles (gym_pusht's pymunk does)"
#endif

static inline uint64_t pushbench_bits(double x)
{
	uint64_t u;
	memcpy(&u, &x, sizeof u);
	return u;
}

/* The last `pow` arguments and result: pow(1, 1) = 1 to start with. */
static __thread uint64_t pushbench_pow_x = 0x3ff0000000000000u, pushbench_pow_y = 0x3ff0000000000000u;
static __thread double pushbench_pow_r = 1.0;

static inline double pushbench_pow(double x, double y)
{
	uint64_t bx = pushbench_bits(x), by = pushbench_bits(y);
	if(bx == 0 && y > 0.0) return 0.0;
	if(bx != pushbench_pow_x || by != pushbench_pow_y){
		pushbench_pow_r = pow(x, y);
		pushbench_pow_x = bx;
		pushbench_pow_y = by;
	}
	return pushbench_pow_r;
}

/* The last non-zero angle and its cosine and sine (cos(+0) = 1, sin(+0) = +0 to start with). */
static __thread uint64_t pushbench_rot_a = 0;
static __thread double pushbench_rot_cos = 1.0, pushbench_rot_sin = 0.0;

static inline void pushbench_rot(double a)
{
	uint64_t ba = pushbench_bits(a);
	if(ba != pushbench_rot_a){
		pushbench_rot_cos = cos(a);
		pushbench_rot_sin = sin(a);
		pushbench_rot_a = ba;
	}
}

static inline double pushbench_cos(double a)
{
	if(pushbench_bits(a) == 0) return 1.0;
	pushbench_rot(a);
	return pushbench_rot_cos;
}

static inline double pushbench_sin(double a)
{
	if(pushbench_bits(a) == 0) return 0.0;
	pushbench_rot(a);
	return pushbench_rot_sin;
}

#undef cpfpow
#define cpfpow pushbench_pow
#undef cpfcos
#define cpfcos pushbench_cos
#undef cpfsin
#define cpfsin pushbench_sin

#endif
