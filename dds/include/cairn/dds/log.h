// cairn-forward: moved to cairn/components/log.h; remove after merge
#pragma once
#include "cairn/components/log.h"
