// The pair loop with AVX-512 lanes (8 pairs) (contact/pair_block.hpp).
#define CRUMBLE_KERNEL_ISA 2
#define CRUMBLE_ISA_NS isa_avx512
#define CRUMBLE_PICK_NAME pick_block_avx512
#define CRUMBLE_PICK_KICK_NAME pick_kick_avx512
#define CRUMBLE_PICK_PASS_NAME pick_pass_avx512
#define CRUMBLE_PICK_SUM_NAME pick_sum_avx512
#include "contact/pair_block.inc"
