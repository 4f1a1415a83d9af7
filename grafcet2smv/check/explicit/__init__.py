"""Return the explicit reference checker: breadth-first search over stable situations, labelling.

The Kripke structure is built with the reference semantics
(``grafcet.semantics.successor``), one event per input vector. The input
vectors are not enumerated blindly: an event is evaluated with a partial input
vector and split on an input only when the semantics reads it, so each state
gets one event per distinct way its transient evolution can go (exactly the
2^n vectors, grouped by what they lead to). CTL is checked by the labelling
algorithms of Clarke, Emerson and Sistla (TOPLAS 1986); fair EG by
decomposition of the p-subgraph into strongly connected components
(networkx), an SCC being fair when each justice constraint holds on one of its
internal edges (edge-based justice, spec §5).

Limits (refused with UNSUPPORTED, never guessed): ``max_branches`` distinct
events from one state, ``max_states`` states and ``max_events`` events in all.
"""

from .checker import ExplicitChecker
from .graph import Graph, TooLarge, build_graph, events_from
from .label import Labeller

__all__ = ["ExplicitChecker", "Graph", "Labeller", "TooLarge", "build_graph", "events_from"]
