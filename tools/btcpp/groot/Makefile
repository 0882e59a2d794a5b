# The Groot2 golden files, made by BehaviorTree.CPP itself (docs/guide/groot.md, "How it is checked"):
#
#   make -C tools/btcpp/groot golden BTCPP_PREFIX=/path/to/install BTCPP_SRC=/path/to/source
#
# BTCPP_PREFIX: a BehaviorTree.CPP 4.10 install built with its Groot2 interface (ZeroMQ);
# BTCPP_SRC: its source checkout, whose commit is recorded beside the files. For each tree of
# trees/, make_case.py exports it and runs it once in pegbt (cases/<tree>/), groot_golden feeds
# that to BT.CPP's FileLogger2 and Groot2Publisher (golden/<tree>/), and the models of a bare
# BT.CPP factory go to pegbt/trees/btcpp_models.xml. The tests compare pegbt's bytes with these
# (tests/trees/test_groot_golden.py) without BT.CPP.
ROOT := $(abspath ../../..)
PYTHON ?= $(ROOT)/.venv/bin/python
BUILD ?= build
PORT ?= 17667
CASES := logic wide
logic_TREE := $(ROOT)/examples/logic.yaml
wide_TREE := $(CURDIR)/trees/wide.yaml

.PHONY: golden build clean

build:
	@test -n "$(BTCPP_PREFIX)" || { echo "give BTCPP_PREFIX=<BehaviorTree.CPP install>"; exit 2; }
	cmake -S . -B $(BUILD) -DCMAKE_PREFIX_PATH=$(BTCPP_PREFIX) -DCMAKE_BUILD_TYPE=Release
	cmake --build $(BUILD)

golden: build
	@test -n "$(BTCPP_SRC)" || { echo "give BTCPP_SRC=<BehaviorTree.CPP source checkout>"; exit 2; }
	$(foreach case,$(CASES),cd $(ROOT) && $(PYTHON) $(CURDIR)/make_case.py $($(case)_TREE) $(CURDIR)/cases/$(case) &&) true
	rm -rf golden && mkdir -p golden
	$(foreach case,$(CASES),LD_LIBRARY_PATH=$(BTCPP_PREFIX)/lib $(BUILD)/groot_golden cases/$(case) golden/$(case) $(PORT) &&) true
	cp golden/logic/builtin_models.xml $(ROOT)/trees/btcpp_models.xml
	rm golden/*/builtin_models.xml
	git -C $(BTCPP_SRC) rev-parse HEAD > golden/BTCPP_COMMIT
	@echo "golden files of BehaviorTree.CPP $$(cat golden/BTCPP_COMMIT) in $(CURDIR)/golden"

clean:
	rm -rf $(BUILD)
