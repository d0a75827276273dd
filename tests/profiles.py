"""Hypothesis example counts for every property test, scaled by HYPOTHESIS_PROFILE.

``make test`` runs each property with its own default count (hundreds at most,
so the suite stays within minutes on two cores). ``HYPOTHESIS_PROFILE=fuzz``
(``make fuzz``) multiplies every count by :data:`FUZZ_FACTOR` (thousands each);
``fuzz-quick`` caps them at 20. Use :func:`examples` instead of a literal
``settings(max_examples=...)``.
"""

from __future__ import annotations

import os

from hypothesis import HealthCheck, settings

#: Selected by ``HYPOTHESIS_PROFILE=fuzz``.
PROFILE = os.environ.get("HYPOTHESIS_PROFILE", "")
#: Each property's default example count is multiplied by this under ``fuzz``.
FUZZ_FACTOR = 15

_COMMON = dict(deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
               print_blob=True)
settings.register_profile("fuzz", max_examples=3000, **_COMMON)
settings.register_profile("fuzz-quick", max_examples=20, **_COMMON)

# Every property runs untimed, its own example count aside: speed belongs in `make bench`,
# and Hypothesis's 200 ms deadline fails properties at random on a loaded machine.
settings.register_profile("untimed", deadline=None)

if PROFILE in ("fuzz", "fuzz-quick"):
    settings.load_profile(PROFILE)
else:
    settings.load_profile("untimed")


def examples(n: int) -> settings:
    """Settings for a property run ``n`` times by default (x FUZZ_FACTOR under ``fuzz``)."""
    if PROFILE == "fuzz":
        n *= FUZZ_FACTOR
    elif PROFILE == "fuzz-quick":
        n = min(n, 20)
    return settings(max_examples=n, **_COMMON)
