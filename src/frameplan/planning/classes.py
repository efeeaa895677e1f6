"""Static predicates of a world entity, from its class noun and its declared types.

The class noun ("refrigerator") maps to taxonomy classes (``Openable_Obj``, ... from
``frameplan.knowledge.taxonomy``), and those to the static predicates the planner reads
(``openable``). A world entity's explicit ``types`` extend what its class gives.
"""

from __future__ import annotations

from frameplan.knowledge.taxonomy import Taxonomy
from frameplan.knowledge.vocabulary import STATIC_PREDICATES

#: Taxonomy class name → static predicate.
CLASS_PREDICATES: dict[str, str] = {
    "Holdable_Obj": "holdable", "Containable_Obj": "container",
    "Supportable_Obj": "support", "Openable_Obj": "openable",
    "Switchable_Obj": "switchable", "Person": "person", "Room": "room",
    "Location": "location", "Food": "food", "Drink": "drink", "Heater": "heater",
}


def static_predicates(taxonomy: Taxonomy, noun: str, types: tuple[str, ...] = ()
                      ) -> frozenset[str]:
    """Static predicates of an entity of class ``noun`` with extra declared ``types``.

    A class that is both a container and a support (a refrigerator, a cabinet) counts as a
    container only: put_down puts things in it, never on top of it, so that "put the milk
    in the fridge" cannot be met by leaving the milk on the fridge. Declared types are
    taken as given.
    """
    preds = {CLASS_PREDICATES[c] for c in taxonomy.classes_of(noun) if c in CLASS_PREDICATES}
    if "container" in preds:
        preds.discard("support")
    return frozenset(preds | {t for t in types if t in STATIC_PREDICATES})
