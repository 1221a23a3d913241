/* calforge plant kernels: the inlining the simulation loops ask for, one
 * definition for every kernel header (GCC and Clang; elsewhere the plain
 * keyword or nothing, the code unchanged).
 *   PLANT_ALWAYS_INLINE  a loop or a step helper inlined into each
 *                        instantiation of a loop (GCC's own heuristics stop
 *                        inlining them once a loop is inlined twice)
 *   PLANT_NOINLINE       kept out of line (the callers say why)
 *   PLANT_MAYBE_UNUSED   a static function a file may include without calling
 * Plain C99, valid C++. */
#ifndef PLANT_INLINE_H
#define PLANT_INLINE_H

#if defined(__GNUC__)
#define PLANT_ALWAYS_INLINE inline __attribute__((always_inline))
#define PLANT_NOINLINE __attribute__((noinline))
#define PLANT_MAYBE_UNUSED __attribute__((unused))
#else
#define PLANT_ALWAYS_INLINE inline
#define PLANT_NOINLINE
#define PLANT_MAYBE_UNUSED
#endif

#endif /* PLANT_INLINE_H */
