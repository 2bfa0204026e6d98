"""The scripting API: one function per CLI command, returning frozen results.

Each function takes the command's options as keyword arguments of the same name (dashes as
underscores; ``--out`` / ``--in`` of ``frf`` and ``couple`` are ``outputs`` / ``inputs``) and
returns a result whose ``to_dict()`` is exactly the command's ``--json`` document: the CLI
calls these functions, so scripts and the command line cannot drift apart.  Errors are the
:mod:`rotormj.errors` exceptions with the messages the CLI prints.
"""

from rotormj.api._common import CaseLike, CommandResult
from rotormj.api.campbell import CampbellResult, campbell
from rotormj.api.case import load_case, with_values
from rotormj.api.frf import FRFResult, couple, frf
from rotormj.api.modal import ModalResult, modal
from rotormj.api.unbalance import UnbalanceResult, unbalance

__all__ = [
    "load_case", "with_values", "modal", "campbell", "frf", "couple", "unbalance",
    "ModalResult", "CampbellResult", "FRFResult", "UnbalanceResult", "CommandResult", "CaseLike",
]
