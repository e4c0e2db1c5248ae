// The batch lane loops for the baseline of the target (SSE2 on x86-64): every CPU.
#define HFX_BATCH_NS batch_portable
#include "batch_run.h"
