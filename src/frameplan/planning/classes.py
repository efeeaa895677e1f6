"""Static predicates of a world entity, from its class noun and its declared types.

The class noun ("refrigerator") maps to taxonomy classes ("Openable_Obj", ...), and those
to the static predicates the planner reads (``openable``). The noun → classes step is the
one place to swap in ``frameplan.knowledge.taxonomy``: until it exists, ``_INTERIM`` below
lists the household nouns the shipped worlds use.
"""

from __future__ import annotations

from frameplan.knowledge.vocabulary import STATIC_PREDICATES

#: Taxonomy class name → static predicate.
CLASS_PREDICATES: dict[str, str] = {
    "Holdable_Obj": "holdable", "Containable_Obj": "container", "Container": "container",
    "Supportable_Obj": "support", "Support": "support", "Openable_Obj": "openable",
    "Switchable_Obj": "switchable", "Person": "person", "Room": "room",
    "Location": "location", "Food": "food", "Drink": "drink",
}

_H, _C, _S, _O, _W = "Holdable_Obj", "Containable_Obj", "Supportable_Obj", "Openable_Obj", \
    "Switchable_Obj"
_L = "Location"


def _nouns(text: str, *classes: str) -> dict[str, tuple[str, ...]]:
    return {noun: classes for noun in text.split()}


# Interim, until frameplan.knowledge.taxonomy lands: the class nouns of the shipped worlds
# (multi-word nouns written with "_", as the worlds write them).
_INTERIM: dict[str, tuple[str, ...]] = {
    **_nouns("room kitchen living_room bedroom bathroom hall hallway dining_room office "
             "corridor kids_room", "Room", _L),
    **_nouns("refrigerator fridge cupboard cabinet medicine_cabinet closet wardrobe drawer "
             "dishwasher toy_box toybox", _C, _O, _L),
    **_nouns("microwave oven", _C, _O, _W, _L),
    **_nouns("door window", _O, _L),
    **_nouns("trash_can bin laundry_basket basket box bathtub sink", _C, _L),
    **_nouns("table coffee_table desk counter shelf bookcase floor sofa couch bed chair "
             "nightstand towel_rack coat_rack", _S, _L),
    **_nouns("stove", _S, _W, _L),
    **_nouns("coffee_maker", _W, _L),
    **_nouns("television tv lamp light radio computer", _W),
    **_nouns("kettle", _H, _C, _W),
    **_nouns("vacuum_cleaner", _H, _W),
    **_nouns("cup mug glass bowl bottle pan pot", _H, _C),
    **_nouns("plate tray", _H, _S),
    **_nouns("food sandwich apple banana bread egg cake cookie orange meat", _H, "Food"),
    **_nouns("beer coke soda water milk juice beverage drink coffee tea wine", _H, "Drink"),
    **_nouns("toy toys ball block doll teddy book cookbook novel notebook pen key keys knife "
             "spoon fork aspirin pill medicine bandage newspaper remote_control phone towel "
             "sponge soap sock toothbrush jacket broom can bag", _H),
    **_nouns("person man woman child user guest", "Person"),
}


def classes_of(noun: str) -> frozenset[str]:
    """Taxonomy classes of a class noun (empty when it is unknown)."""
    return frozenset(_INTERIM.get(noun.strip().lower().replace(" ", "_"), ()))


def static_predicates(noun: str, types: tuple[str, ...] = ()) -> frozenset[str]:
    """Static predicates of an entity of class ``noun`` with extra declared ``types``."""
    preds = {CLASS_PREDICATES[c] for c in classes_of(noun) if c in CLASS_PREDICATES}
    return frozenset(preds | {t for t in types if t in STATIC_PREDICATES})
