"""Whole corpora: many takes analysed at once on Dask into tables (docs/corpus.md).

``batch(inputs, "corpus.parquet")`` finds the takes (``inputs``), analyses each on a worker
(``take``, ``engine``; the last ones begin while the cluster starts, ``head``), reuses
unchanged takes of a former run (``identity``) and writes the takes, segments and errors
tables (``tables``). Dask is the ``corpus`` extra; without it ``batch`` says how to install it.
"""

from motionscope.corpus.build import Corpus, batch

__all__ = ["Corpus", "batch"]
