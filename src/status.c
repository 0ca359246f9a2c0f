#include "ftanalyze/status.h"

const char *ft_strerror(ft_status st)
{
	switch (st) {
	case FT_OK: return "success";
	case FT_ENOMEM: return "out of memory";
	case FT_EINVAL: return "invalid arguments";
	case FT_EDOM: return "outside the workspace";
	case FT_ELIMIT: return "more than the limit";
	case FT_EMAXITER: return "no convergence in the allowed steps";
	case FT_ESINGULAR: return "singular configuration";
	case FT_EINERTIA: return "inertia matrix singular to working precision";
	case FT_ELAPACK: return "singular value decomposition failed to converge";
	case FT_ERANGE: return "a result is beyond the range of a double";
	case FT_ESTOPPED: return "stopped";
	case FT_EIO: return "input or output error";
	}
	return "unknown status";
}
