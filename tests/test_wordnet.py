from frameplan.knowledge.resources import WORDNET, locate
from frameplan.knowledge.wordnet import is_a, wordnet_stats


def test_beer_is_a_beverage(wordnet):
    assert is_a(wordnet, "beer", "beverage")
    assert is_a(wordnet, "coke", "beverage")
    assert is_a(wordnet, "fridge", "container") or is_a(wordnet, "fridge", "appliance")


def test_furniture_is_not_a_beverage(wordnet):
    assert not is_a(wordnet, "table", "beverage")
    assert not is_a(wordnet, "beer", "furniture")
    assert not is_a(wordnet, "beer", "no-such-word")


def test_version_and_synset_counts(tmp_path):
    stats = wordnet_stats(locate(WORDNET), cache=tmp_path)
    assert stats.version == "3.0"
    assert stats.total == 117659
    assert stats.synsets["n"] == 82115 and stats.synsets["v"] == 13767
    cached = wordnet_stats(locate(WORDNET), cache=tmp_path)
    assert cached == stats


def test_singulars_of_an_unlemmatised_plural_likeliest_first():
    from frameplan.knowledge.taxonomy import load_taxonomy, singular_forms

    assert singular_forms("plates")[0] == "plate"  # no plat (a map)
    assert singular_forms("boxes")[0] == "box" and singular_forms("dishes")[0] == "dish"
    assert "tomato" in singular_forms("tomatoes") and singular_forms("cookies")[0] == "cookie"
    taxonomy = load_taxonomy()
    assert taxonomy.sense("plates").synset == "plate.n.04"
    assert taxonomy.sense("tubes").synset == taxonomy.sense("tube").synset


def test_a_compound_written_as_one_word_is_its_head():
    from frameplan.knowledge.taxonomy import load_taxonomy

    taxonomy = load_taxonomy()
    # VirtualHome's object names; WordNet has neither word
    assert taxonomy.sense("cookingpot").synset == taxonomy.sense("pot").synset
    assert taxonomy.sense("kitchentables").synset == taxonomy.sense("table").synset
    assert taxonomy.sense("toothpaste").synset == "toothpaste.n.01"  # WordNet's own word
    assert taxonomy.sense("qwxzpot").synset is not None  # any three letters before a noun
    assert taxonomy.sense("tvstand").synset is None and taxonomy.sense("zzzz").synset is None
    assert taxonomy.sense("information").synset is None  # a WordNet noun: never split


def test_the_hypernym_graph_is_built_ahead_once_and_read_without_wordnet(tmp_path):
    # a planner builds the graph while loading: on a new machine its first request used
    # to spend its whole time budget opening WordNet ("clean up toys" failed in the demo)
    from frameplan.knowledge.hypernyms import Hypernyms

    first = Hypernyms(cache=tmp_path)
    assert not list(tmp_path.glob("hypernym-graph-*.json.gz"))
    first.ensure_graph()
    assert len(list(tmp_path.glob("hypernym-graph-*.json.gz"))) == 1
    again = Hypernyms(cache=tmp_path)
    again.ensure_graph()  # cached: not read until used
    assert again._graph is None and again._wn is None
    assert again.is_a("beer.n.01", "beverage.n.01")
    assert not again.is_a("table.n.02", "beverage.n.01")
    assert again._wn is None  # closed over the cached graph, WordNet never opened
