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
_INTERIM: dict[str, tuple[str, ...]] = {
    **{n: ("Room", "Location") for n in (
        "room", "kitchen", "living room", "living_room", "bedroom", "bathroom", "hall",
        "hallway", "dining room", "office", "corridor")},
    **{n: (_C, _O, "Location") for n in (
        "refrigerator", "fridge", "cabinet", "cupboard", "drawer", "microwave", "oven",
        "dishwasher", "wardrobe", "closet")},
    **{n: (_S, "Location") for n in (
        "table", "desk", "counter", "shelf", "floor", "sofa", "couch", "bed", "chair",
        "nightstand", "sink", "stove")},
    **{n: (_C, "Location") for n in ("toybox", "box", "basket", "bin", "trash can")},
    **{n: (_H, "Food") for n in (
        "food", "apple", "banana", "bread", "sandwich", "cake", "cookie", "orange", "meat")},
    **{n: (_H, "Drink") for n in (
        "beer", "coke", "soda", "water", "milk", "juice", "beverage", "drink", "coffee",
        "tea", "wine")},
    **{n: (_H,) for n in (
        "cup", "mug", "glass", "plate", "bowl", "bottle", "toy", "toys", "aspirin", "pill",
        "medicine", "book", "remote", "remote control", "phone", "towel", "sponge", "knife",
        "spoon", "fork", "can", "newspaper", "keys", "bag")},
    **{n: (_W,) for n in ("television", "tv", "lamp", "light", "radio", "computer")},
    **{n: ("Person",) for n in ("person", "man", "woman", "child", "user", "guest")},
}


def classes_of(noun: str) -> frozenset[str]:
    """Taxonomy classes of a class noun (empty when it is unknown)."""
    return frozenset(_INTERIM.get(noun.strip().lower(), ()))


def static_predicates(noun: str, types: tuple[str, ...] = ()) -> frozenset[str]:
    """Static predicates of an entity of class ``noun`` with extra declared ``types``."""
    preds = {CLASS_PREDICATES[c] for c in classes_of(noun) if c in CLASS_PREDICATES}
    return frozenset(preds | {t for t in types if t in STATIC_PREDICATES})
