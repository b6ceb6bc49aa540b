#include "evolution/run.h"
#include "storage/checkpoint_file.h"
