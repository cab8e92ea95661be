// The pair loop with one pair at a time (contact/pair_block.hpp).
#define CRUMBLE_KERNEL_ISA 0
#define CRUMBLE_ISA_NS isa_scalar
#define CRUMBLE_PICK_NAME pick_block_scalar
#define CRUMBLE_PICK_KICK_NAME pick_kick_scalar
#define CRUMBLE_PICK_PASS_NAME pick_pass_scalar
#define CRUMBLE_PICK_SUM_NAME pick_sum_scalar
#include "contact/pair_block.inc"
