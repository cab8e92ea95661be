// The pair loop with AVX2 + FMA lanes (4 pairs) (contact/pair_block.hpp).
#define CRUMBLE_KERNEL_ISA 1
#define CRUMBLE_ISA_NS isa_avx2
#define CRUMBLE_PICK_NAME pick_block_avx2
#define CRUMBLE_PICK_KICK_NAME pick_kick_avx2
#define CRUMBLE_PICK_PASS_NAME pick_pass_avx2
#define CRUMBLE_PICK_SUM_NAME pick_sum_avx2
#include "contact/pair_block.inc"
