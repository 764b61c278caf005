# core of frontier (see components/frontier/README.md)
