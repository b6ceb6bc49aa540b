#include "storage/job.h"
#include "evolution/run.h"
